// What a tracked device reports: a timestamped pose of the headset or one controller.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "sparsebody/export.hpp"
#include "sparsebody/geometry.hpp"

namespace sparsebody::api {

enum class Device : std::uint8_t { head, left_hand, right_hand };
inline constexpr std::size_t kDeviceCount = 3;

// "head", "left_hand", "right_hand" (the device log's names); "" for a value out of range.
SPARSEBODY_API std::string_view device_name(Device device) noexcept;
SPARSEBODY_API std::optional<Device> device_from_name(std::string_view name) noexcept;

struct Sample {
  std::int64_t t_ns = 0;  // monotonic nanoseconds, one clock for all three devices
  Device device = Device::head;
  Pose pose;  // the device's pose in the world frame
};

}  // namespace sparsebody::api
