#include "core/device_sample.hpp"

namespace sparsebody {

std::optional<DeviceRole> device_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    if (kDeviceNames[i] == name) return static_cast<DeviceRole>(i);
  }
  return std::nullopt;
}

}  // namespace sparsebody
