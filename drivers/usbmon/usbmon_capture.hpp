// Reads a Linux usbmon capture, pcap or pcapng as tcpdump and Wireshark write them on
// usbmonN (link types 189 and 220), through libpcap. Real captures are messy, so:
// - the header size is found from the records themselves, not trusted from the link type
//   (older libpcap wrote 64-byte mmapped headers under 189);
// - a record cut short by the capture's snap length, or a transfer the kernel captured
//   only in part, is marked cut, with exactly the bytes that are there;
// - records that are not usbmon events are counted and skipped.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/result.hpp"
#include "core/time.hpp"
#include "drivers/usbmon/usbmon_header.hpp"

using pcap_t = struct pcap;

namespace sparsebody {

struct UsbEvent {
  UsbmonHeader header;
  std::span<const std::uint8_t> data;  // what the capture holds of the transfer's data
  TimeNs t_ns = 0;                     // the capture's clock (CLOCK_REALTIME for usbmon)
  bool cut = false;                    // the transfer carried more than `data`
};

struct PcapInput;  // usbmon_capture.cpp

class UsbmonCapture {
 public:
  // Refuses what is not a pcap/pcapng file, or a capture of something other than USB.
  static Result<UsbmonCapture> open(const std::string& path);
  // The same from bytes in memory, which must outlive the capture; `name` for messages.
  static Result<UsbmonCapture> open_bytes(std::span<const std::uint8_t> bytes, const std::string& name);

  UsbmonCapture(UsbmonCapture&&) noexcept;
  UsbmonCapture& operator=(UsbmonCapture&&) noexcept;
  ~UsbmonCapture();

  // The next usbmon event, valid until the next call; false at the end of the file.
  bool next(UsbEvent& out);

  int link_type() const { return link_type_; }
  std::size_t header_bytes() const { return header_bytes_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t malformed() const { return malformed_; }  // records that are no usbmon event

 private:
  UsbmonCapture() = default;
  static Result<UsbmonCapture> open_input(const PcapInput& in);
  struct Closer {
    void operator()(pcap_t* p) const;
  };
  std::unique_ptr<pcap_t, Closer> pcap_;
  int link_type_ = 0;
  std::size_t header_bytes_ = kUsbmonHeaderBytes;
  std::uint64_t records_ = 0, malformed_ = 0;
};

}  // namespace sparsebody
