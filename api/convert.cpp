#include "api/convert.hpp"

#include <cmath>
#include <string>

namespace sparsebody::api {

sparsebody::Skeleton to_internal(const Skeleton& s) noexcept {
  sparsebody::Skeleton out;
  for (std::size_t j = 0; j < kJointCount; ++j) out.offsets[j] = to_internal(s.offsets[j]);
  return out;
}

Skeleton to_api(const sparsebody::Skeleton& s) noexcept {
  Skeleton out;
  for (std::size_t j = 0; j < kJointCount; ++j) out.offsets[j] = to_api(s.offsets[j]);
  return out;
}

void to_api(const TrackerTick& tick, Body& out) noexcept {
  out.t_ns = tick.devices.t_ns;
  out.tick = tick.devices.index;
  out.stream = tick.stream;
  out.valid = tick.has_body && tick.body.valid;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    out.joints[j] = to_api(tick.body.world[j]);
    out.local_rotations[j] = to_api(tick.body.local_rotations[j]);
  }
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    out.devices[d] = to_api(tick.devices.poses[d]);
    out.device_states[d] = static_cast<DeviceState>(tick.devices.state[d]);
  }
}

PushResult to_api(sparsebody::PushResult r) noexcept {
  using R = sparsebody::PushResult;
  switch (r) {
    case R::accepted:
      return PushResult::accepted;
    case R::renormalised:
      return PushResult::repaired;
    case R::accepted_after_reset:
      return PushResult::accepted_after_clock_jump;
    case R::rejected_non_finite:
      return PushResult::rejected_non_finite;
    case R::rejected_quaternion:
      return PushResult::rejected_quaternion;
    case R::rejected_out_of_order:
      return PushResult::rejected_out_of_order;
    case R::rejected_duplicate:
      return PushResult::rejected_duplicate;
  }
  return PushResult::rejected_device;
}

TrackerCounts to_api(const InputStats& stats, std::uint64_t rejected_device) noexcept {
  TrackerCounts out;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const DeviceInputStats& s = stats.device[d];
    out.devices[d] = {s.accepted, s.renormalised, s.rejected(), s.lost_events,
                      s.extrapolated_ticks};
  }
  out.rejected_device = rejected_device;
  out.clock_jumps = stats.clock_jumps;
  out.ticks = stats.ticks;
  return out;
}

namespace {

Error setting(const std::string& what) {
  return Error{ErrorCode::invalid_argument, "TrackerSettings." + what};
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

Result<TrackerOptions> tracker_options(const TrackerSettings& s) {
  if (s.timing != TrackerSettings::Timing::wait_for_samples &&
      s.timing != TrackerSettings::Timing::extrapolate)
    return setting("timing: neither wait_for_samples nor extrapolate");
  if (!(s.max_extrapolation_ms >= 0.0 && s.max_extrapolation_ms <= 1000.0))
    return setting("max_extrapolation_ms: " + std::to_string(s.max_extrapolation_ms) +
                   " is not within 0 to 1000");
  if (!(s.lost_after_ms >= 1.0 && s.lost_after_ms <= 10000.0))
    return setting("lost_after_ms: " + std::to_string(s.lost_after_ms) +
                   " is not within 1 to 10000");
  for (std::size_t j = 1; j < kJointCount; ++j)
    if (!finite(s.skeleton.offsets[j]))
      return setting("skeleton: the offset of " + std::string(joint_name(static_cast<Joint>(j))) +
                     " is not finite");
  const double height = s.skeleton.head_height();
  // A person's head joint, from a small child's to the tallest adult's.
  if (!(height >= 0.5 && height <= 2.5))
    return setting("skeleton: its head is " + std::to_string(height) +
                   " m above its feet, not 0.5 to 2.5 m; give offsets in metres");
  TrackerOptions o;
  o.skeleton = to_internal(s.skeleton);
  o.align.policy =
      s.timing == TrackerSettings::Timing::extrapolate ? LatePolicy::extrapolate : LatePolicy::wait;
  o.align.max_extrapolation_ns = static_cast<TimeNs>(s.max_extrapolation_ms * 1e6);
  o.align.lost_after_ns = static_cast<TimeNs>(s.lost_after_ms * 1e6);
  return o;
}

}  // namespace sparsebody::api
