#include "viewer/view_tick.hpp"

#include "tracker/body_tracker.hpp"

namespace sparsebody {

namespace {

std::array<float, 3> to_floats(const Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

void fill_view_tick(const TrackerTick& tick, TimeNs latency_ns, ViewTick& out) noexcept {
  out.index = tick.devices.index;
  out.t_s = static_cast<double>(tick.devices.t_ns) / 1e9;
  out.valid = tick.body.valid;
  for (std::size_t j = 0; j < kJointCount; ++j) out.joints[j] = to_floats(tick.body.world[j].position);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const Pose& p = tick.devices.poses[d];
    out.devices[d].position = to_floats(p.position);
    out.devices[d].orientation = {static_cast<float>(p.orientation.w()),
                                  static_cast<float>(p.orientation.x()),
                                  static_cast<float>(p.orientation.y()),
                                  static_cast<float>(p.orientation.z())};
    out.devices[d].state = tick.devices.state[d];
  }
  out.latency_ms = latency_ns > 0 ? static_cast<float>(static_cast<double>(latency_ns) / 1e6)
                                  : std::numeric_limits<float>::quiet_NaN();
  out.compute_ms = static_cast<float>(static_cast<double>(tick.compute_ns) / 1e6);
}

void set_view_truth(const JointPoses& truth, ViewTick& out) noexcept {
  out.has_truth = true;
  for (std::size_t j = 0; j < kJointCount; ++j) out.truth[j] = to_floats(truth[j].position);
}

}  // namespace sparsebody
