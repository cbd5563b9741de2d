// What a tracked device reports: a timestamped pose for one role. Drivers, the
// simulator and log replay all produce these; the pipeline consumes them.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "core/pose.hpp"
#include "core/time.hpp"

namespace sparsebody {

enum class DeviceRole : std::size_t { head, left_hand, right_hand };
// No tracked device is further than this from its origin (metres); a position beyond it is
// garbage, and squared or summed in the features it would overflow to infinity.
inline constexpr double kMaxPositionM = 1e4;
inline constexpr std::size_t kDeviceCount = 3;
inline constexpr std::array<std::string_view, kDeviceCount> kDeviceNames = {"head", "left_hand",
                                                                            "right_hand"};

constexpr std::size_t index(DeviceRole r) {
  return static_cast<std::size_t>(r);
}
inline std::string_view name(DeviceRole r) {
  return kDeviceNames[index(r)];
}
std::optional<DeviceRole> device_from_name(std::string_view name);

struct DeviceSample {
  TimeNs t_ns = 0;
  DeviceRole device = DeviceRole::head;
  Pose pose;
};

}  // namespace sparsebody
