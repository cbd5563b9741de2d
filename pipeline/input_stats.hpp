// Counters of what the aligner accepted, repaired and rejected. Bad input is counted,
// never fatal.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/device_sample.hpp"

namespace sparsebody {

struct DeviceInputStats {
  std::uint64_t accepted = 0;
  std::uint64_t renormalised = 0;         // quaternion slightly off unit, repaired
  std::uint64_t rejected_non_finite = 0;  // NaN or Inf in position or rotation, or a position beyond kMaxPositionM
  std::uint64_t rejected_quaternion = 0;  // quaternion norm beyond tolerance
  std::uint64_t rejected_out_of_order = 0;
  std::uint64_t rejected_duplicate = 0;
  std::uint64_t overflow_dropped = 0;  // oldest buffered sample dropped (ring full)
  std::uint64_t lost_events = 0;       // went silent past the lost threshold
  std::uint64_t recovered_events = 0;  // came back after being lost
  std::uint64_t extrapolated_ticks = 0;

  std::uint64_t rejected() const {
    return rejected_non_finite + rejected_quaternion + rejected_out_of_order + rejected_duplicate;
  }
};

struct InputStats {
  std::array<DeviceInputStats, kDeviceCount> device;
  std::uint64_t clock_jumps = 0;  // each one reset the buffer
  std::uint64_t ticks = 0;

  std::string summary() const;
};

}  // namespace sparsebody
