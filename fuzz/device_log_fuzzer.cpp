// The device-log reader (drivers/device_log/device_log.hpp), as `replay --log`, `features`
// and the daemon's device-log source read files. What parses must survive our writer:
// written and read back, exactly the same samples.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "drivers/device_log/device_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto samples = parse_device_log(text, "fuzz.csv");
  if (!samples) return 0;
  auto again = parse_device_log(format_device_log(samples.value()), "fuzz-again.csv");
  if (!again || again.value().size() != samples.value().size()) std::abort();
  for (std::size_t i = 0; i < samples.value().size(); ++i) {
    const DeviceSample& x = samples.value()[i];
    const DeviceSample& y = again.value()[i];
    if (x.t_ns != y.t_ns || x.device != y.device || x.pose.position != y.pose.position ||
        x.pose.orientation.coeffs() != y.pose.orientation.coeffs())
      std::abort();
  }
  return 0;
}
