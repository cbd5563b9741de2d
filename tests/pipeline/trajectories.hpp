// Analytic device trajectories for pipeline tests: the features they must produce are
// known in closed form.
#pragma once

#include <algorithm>
#include <array>
#include <functional>
#include <vector>

#include "core/device_sample.hpp"
#include "core/rotation.hpp"

namespace sparsebody::testing {

using Trajectory = std::function<Pose(double t_seconds)>;

struct DeviceTiming {
  double rate_hz = 60.0;
  TimeNs phase_ns = 0;
};

inline std::vector<DeviceSample> sample_devices(
    const std::array<Trajectory, kDeviceCount>& traj,
    const std::array<DeviceTiming, kDeviceCount>& timing, double seconds) {
  std::vector<DeviceSample> out;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    for (std::size_t k = 0;; ++k) {
      const TimeNs t =
          timing[d].phase_ns +
          static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / timing[d].rate_hz));
      if (ns_to_seconds(t) > seconds) break;
      out.push_back({t, static_cast<DeviceRole>(d), traj[d](ns_to_seconds(t))});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const DeviceSample& a, const DeviceSample& b) { return a.t_ns < b.t_ns; });
  return out;
}

inline Trajectory constant_velocity(Vec3 p0, Vec3 v, Quat q = Quat::Identity()) {
  return [=](double t) { return Pose{p0 + v * t, q}; };
}

// Constant world-frame angular velocity: R(t) = exp(omega t) R0.
inline Trajectory constant_angular_velocity(Vec3 p, Vec3 axis, double rad_per_s, Quat r0) {
  return [=](double t) { return Pose{p, (axis_angle(axis, rad_per_s * t) * r0).normalized()}; };
}

inline std::array<DeviceTiming, kDeviceCount> typical_timing() {
  return {DeviceTiming{90.0, 1'234'567}, DeviceTiming{60.0, 4'000'000},
          DeviceTiming{60.0, 9'500'001}};
}

}  // namespace sparsebody::testing
