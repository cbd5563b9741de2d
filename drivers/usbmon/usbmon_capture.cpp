#include "drivers/usbmon/usbmon_capture.hpp"

#include <pcap/pcap.h>

#include <array>
#include <cstdint>
#include <cstdio>

namespace sparsebody {

// A capture file, or one in memory (the fuzzer's input, read through fmemopen exactly as a
// file is).
struct PcapInput {
  std::string name;
  std::span<const std::uint8_t> bytes;  // empty: `name` is the file
  bool in_memory = false;
};

namespace {

// Records looked at to tell the header size; a capture's first events are enough.
constexpr int kRecordsToProbe = 256;
constexpr std::size_t kIsoDescriptorBytes = 16;

Result<pcap_t*> open_pcap(const PcapInput& in) {
  std::array<char, PCAP_ERRBUF_SIZE> error{};
  pcap_t* p = nullptr;
  if (!in.in_memory) {
    p = pcap_open_offline_with_tstamp_precision(in.name.c_str(), PCAP_TSTAMP_PRECISION_NANO, error.data());
  } else if (std::FILE* f = in.bytes.empty() ? nullptr
                                              : fmemopen(const_cast<std::uint8_t*>(in.bytes.data()),
                                                         in.bytes.size(), "rb")) {
    p = pcap_fopen_offline_with_tstamp_precision(f, PCAP_TSTAMP_PRECISION_NANO, error.data());
    if (p == nullptr) std::fclose(f);  // on success pcap_close closes it
  } else {
    std::snprintf(error.data(), error.size(), "empty");
  }
  if (p == nullptr)
    return Error{in.name + ": not a readable pcap or pcapng capture (" + std::string(error.data()) +
                 "); record one with `tcpdump -i usbmonN -w FILE` or Wireshark on usbmonN"};
  return p;
}

// How well a header size explains a record: its captured length is exactly header plus
// the data the header says was captured (a cut record explains nothing either way).
int fit(const pcap_pkthdr& r, const std::uint8_t* bytes, std::size_t header_bytes) {
  const auto h = parse_usbmon_header(std::span(bytes, r.caplen), header_bytes);
  if (!h) return -1;
  std::uint64_t expected = header_bytes + static_cast<std::uint64_t>(h->data_length);
  if (header_bytes == kUsbmonMmappedHeaderBytes && h->type == UsbTransferType::isochronous)
    expected += static_cast<std::uint64_t>(h->iso_descriptors) * kIsoDescriptorBytes;
  if (r.caplen == expected) return 1;
  return r.caplen < expected && r.caplen < r.len ? 0 : -1;
}

}  // namespace

void UsbmonCapture::Closer::operator()(pcap_t* p) const {
  pcap_close(p);
}

UsbmonCapture::UsbmonCapture(UsbmonCapture&&) noexcept = default;
UsbmonCapture& UsbmonCapture::operator=(UsbmonCapture&&) noexcept = default;
UsbmonCapture::~UsbmonCapture() = default;

Result<UsbmonCapture> UsbmonCapture::open(const std::string& path) { return open_input({path, {}, false}); }

Result<UsbmonCapture> UsbmonCapture::open_bytes(std::span<const std::uint8_t> bytes, const std::string& name) {
  return open_input({name, bytes, true});
}

Result<UsbmonCapture> UsbmonCapture::open_input(const PcapInput& in) {
  const std::string& path = in.name;
  auto probe = open_pcap(in);
  if (!probe) return probe.error();
  const int link = pcap_datalink(probe.value());
  if (link != kLinkTypeUsbLinux && link != kLinkTypeUsbLinuxMmapped) {
    const char* name = pcap_datalink_val_to_name(link);
    pcap_close(probe.value());
    return Error{path + ": a capture of " + std::string(name ? name : "an unknown link type") +
                 " (link type " + std::to_string(link) +
                 "), not of USB; capture on a usbmonN interface (link type 189 or 220)"};
  }
  std::array<int, 2> score{};  // 48-byte, 64-byte
  pcap_pkthdr* record = nullptr;
  const std::uint8_t* bytes = nullptr;
  for (int i = 0; i < kRecordsToProbe && pcap_next_ex(probe.value(), &record, &bytes) == 1; ++i) {
    score[0] += fit(*record, bytes, kUsbmonHeaderBytes);
    score[1] += fit(*record, bytes, kUsbmonMmappedHeaderBytes);
  }
  pcap_close(probe.value());

  auto p = open_pcap(in);
  if (!p) return p.error();
  UsbmonCapture c;
  c.pcap_.reset(p.value());
  c.link_type_ = link;
  const bool mmapped = score[1] != score[0] ? score[1] > score[0] : link == kLinkTypeUsbLinuxMmapped;
  c.header_bytes_ = mmapped ? kUsbmonMmappedHeaderBytes : kUsbmonHeaderBytes;
  return c;
}

bool UsbmonCapture::next(UsbEvent& out) {
  pcap_pkthdr* record = nullptr;
  const std::uint8_t* bytes = nullptr;
  while (pcap_next_ex(pcap_.get(), &record, &bytes) == 1) {
    ++records_;
    const std::span<const std::uint8_t> r(bytes, record->caplen);
    const auto h = parse_usbmon_header(r, header_bytes_);
    // Seconds before 1970, or so late that nanoseconds would not fit in int64 (2262), or
    // microseconds beyond a second, cannot come from usbmon: not an event.
    if (!h || h->ts_sec < 0 || h->ts_sec >= INT64_MAX / kNsPerSecond - 1 || h->ts_usec < 0 || h->ts_usec >= 1'000'000) {
      ++malformed_;
      continue;
    }
    std::size_t offset = header_bytes_;
    if (header_bytes_ == kUsbmonMmappedHeaderBytes && h->type == UsbTransferType::isochronous)
      offset += static_cast<std::size_t>(std::min<std::uint64_t>(h->iso_descriptors, 1024)) *
                kIsoDescriptorBytes;
    const std::size_t present = r.size() > offset ? r.size() - offset : 0;
    const std::size_t captured = std::min<std::size_t>(present, h->data_length);
    out.header = *h;
    out.data = r.subspan(std::min(offset, r.size()), captured);
    out.t_ns = h->ts_sec * kNsPerSecond + static_cast<TimeNs>(h->ts_usec) * 1000;
    // Completions of IN transfers carry urb_length bytes; submissions of OUT ones do.
    const bool carries = h->in() ? h->event == 'C' : h->event == 'S';
    out.cut = captured < h->data_length || (carries && h->data_length < h->urb_length);
    return true;
  }
  return false;
}

}  // namespace sparsebody
