// A usbmon capture (drivers/usbmon/usbmon_capture.hpp) as `decode`, `devices` and the
// capture source read one: libpcap's pcap/pcapng reading (fuzzed upstream too), then our
// part, the usbmon headers of link types 189 and 220 and the data each record holds.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "drivers/usbmon/usbmon_capture.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  auto capture = UsbmonCapture::open_bytes(std::span<const std::uint8_t>(data, size), "fuzz.pcapng");
  if (!capture) return 0;
  UsbEvent e;
  for (int i = 0; i < 100'000 && capture.value().next(e); ++i) {
    // What an event holds lies within its record.
    volatile std::uint8_t sum = 0;
    for (const std::uint8_t b : e.data) sum = static_cast<std::uint8_t>(sum + b);
    if (e.t_ns < 0) std::abort();
  }
  return 0;
}
