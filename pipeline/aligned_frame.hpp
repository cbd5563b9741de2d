// One tick of the model's grid: every device's pose at the tick instant.
#pragma once

#include <array>
#include <cstdint>

#include "core/device_sample.hpp"

namespace sparsebody {

enum class DeviceState : std::uint8_t {
  interpolated,  // bracketed by two samples no further apart than the lost threshold
  extrapolated,  // beyond the newest sample, within the extrapolation bound (live only)
  lost,          // no usable sample: the pose is the last one held
};

struct AlignedFrame {
  TimeNs t_ns = 0;
  std::uint64_t index = 0;  // tick number since the last reset (0 = first tick)
  std::array<Pose, kDeviceCount> poses;
  std::array<DeviceState, kDeviceCount> state{};

  // Qualified: the member `index` hides the free function.
  bool device_valid(DeviceRole r) const { return state[sparsebody::index(r)] != DeviceState::lost; }
  bool valid() const {
    for (auto s : state)
      if (s == DeviceState::lost) return false;
    return true;
  }
};

}  // namespace sparsebody
