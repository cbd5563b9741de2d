#include "pipeline/aligner.hpp"

#include <cmath>

#include "core/rotation.hpp"

namespace sparsebody {

Aligner::Aligner(const AlignerConfig& config) : config_(config) {}

void Aligner::reset() {
  for (auto& r : rings_) r.clear();
  lost_.fill(false);
  has_held_.fill(false);
  has_grid_ = false;
  tick_index_ = 0;
  any_sample_ = false;
}

TimeNs Aligner::tick_time(std::uint64_t k) const {
  // Computed from the grid start each time, so the grid never drifts.
  return grid_start_ +
         static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / config_.rate_hz));
}

bool Aligner::newest(DeviceRole role, DeviceSample& out) const {
  const auto& ring = rings_[index(role)];
  if (ring.empty()) return false;
  out = ring.newest();
  return true;
}

PushResult Aligner::push(const DeviceSample& in) {
  const std::size_t d = index(in.device);
  DeviceInputStats& st = stats_.device[d];
  DeviceSample s = in;
  const Vec3& p = s.pose.position;
  const Quat& q = s.pose.orientation;
  // A position beyond kMaxPositionM counts as not finite: no device reports one.
  if (!(std::abs(p.x()) <= kMaxPositionM && std::abs(p.y()) <= kMaxPositionM &&
        std::abs(p.z()) <= kMaxPositionM) ||
      !std::isfinite(q.w()) || !std::isfinite(q.x()) || !std::isfinite(q.y()) ||
      !std::isfinite(q.z())) {
    ++st.rejected_non_finite;
    return PushResult::rejected_non_finite;
  }
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > config_.quat_norm_tolerance) {
    ++st.rejected_quaternion;
    return PushResult::rejected_quaternion;
  }
  PushResult result = PushResult::accepted;
  const bool repaired = std::abs(norm - 1.0) > 1e-6;
  if (repaired) {
    s.pose.orientation.coeffs() /= norm;
    result = PushResult::renormalised;
  }

  auto& ring = rings_[d];
  // Timestamps come from outside: the gaps are taken without signed overflow, also near the
  // int64 limits (a - b as unsigned is exact whenever a > b).
  const auto gap = [](TimeNs later, TimeNs earlier) {
    return static_cast<std::uint64_t>(later) - static_cast<std::uint64_t>(earlier);
  };
  const auto jump = static_cast<std::uint64_t>(config_.clock_jump_ns);
  const bool forward_jump = any_sample_ && s.t_ns > latest_ && gap(s.t_ns, latest_) > jump;
  const bool backward_jump =
      !ring.empty() && s.t_ns < ring.newest().t_ns && gap(ring.newest().t_ns, s.t_ns) > jump;
  if (forward_jump || backward_jump) {
    ++stats_.clock_jumps;
    reset();
    result = PushResult::accepted_after_reset;
  } else if (!ring.empty() && s.t_ns == ring.newest().t_ns) {
    ++st.rejected_duplicate;
    return PushResult::rejected_duplicate;
  } else if (!ring.empty() && s.t_ns < ring.newest().t_ns) {
    ++st.rejected_out_of_order;
    return PushResult::rejected_out_of_order;
  }

  if (!ring.push(s)) ++st.overflow_dropped;
  ++st.accepted;
  st.renormalised += repaired;  // counted once accepted: a repaired duplicate is a duplicate
  latest_ = any_sample_ && latest_ > s.t_ns ? latest_ : s.t_ns;
  any_sample_ = true;
  return result;
}

bool Aligner::next_tick(TimeNs now, AlignedFrame& out) {
  if (!has_grid_) {
    TimeNs start = 0;
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      if (rings_[d].empty()) return false;
      if (d == 0 || rings_[d][0].t_ns > start) start = rings_[d][0].t_ns;
    }
    has_grid_ = true;
    grid_start_ = start;
    tick_index_ = 0;
  }
  const TimeNs t = tick_time(tick_index_);
  // Never a tick after `now`: samples are all in the past, so only a tick of devices
  // declared lost could be, and with every device silent those would run ahead without end.
  if (now < t) return false;

  // Decide every device before touching any state, so a tick that is not ready yet
  // leaves nothing half-done.
  std::array<Pose, kDeviceCount> poses;
  std::array<DeviceState, kDeviceCount> states{};
  std::array<std::size_t, kDeviceCount> keep_from{};
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const auto& ring = rings_[d];
    std::size_t b = 0;
    while (b < ring.size() && ring[b].t_ns < t) ++b;
    if (b < ring.size() && ring[b].t_ns == t) {
      poses[d] = ring[b].pose;
      states[d] = DeviceState::interpolated;
      keep_from[d] = b;
    } else if (b < ring.size() && b > 0) {
      const DeviceSample& s0 = ring[b - 1];
      const DeviceSample& s1 = ring[b];
      const double w = static_cast<double>(t - s0.t_ns) / static_cast<double>(s1.t_ns - s0.t_ns);
      if (s1.t_ns - s0.t_ns <= config_.lost_after_ns) {
        poses[d].position = (1.0 - w) * s0.pose.position + w * s1.pose.position;
        poses[d].orientation = slerp(s0.pose.orientation, s1.pose.orientation, w);
        states[d] = DeviceState::interpolated;
      } else {  // bracketed only across a gap longer than the lost threshold
        poses[d] = s0.pose;
        states[d] = DeviceState::lost;
      }
      keep_from[d] = b - 1;
    } else if (b < ring.size()) {  // every buffered sample is after t (ring overflowed)
      poses[d] = ring[0].pose;
      states[d] = DeviceState::lost;
      keep_from[d] = 0;
    } else {  // nothing at or after t yet
      const DeviceSample& n = ring.newest();
      const std::size_t last = ring.size() - 1;
      keep_from[d] = last > 0 ? last - 1 : 0;
      if (config_.policy == LatePolicy::extrapolate && t - n.t_ns <= config_.max_extrapolation_ns) {
        // Linear in position, constant angular velocity in rotation; with a single
        // sample (a device just started) the pose is held.
        poses[d] = n.pose;
        if (ring.size() >= 2) {
          const DeviceSample& p = ring[last - 1];
          const double w = static_cast<double>(t - p.t_ns) / static_cast<double>(n.t_ns - p.t_ns);
          poses[d].position = p.pose.position + w * (n.pose.position - p.pose.position);
          poses[d].orientation = slerp(p.pose.orientation, n.pose.orientation, w);
        }
        states[d] = DeviceState::extrapolated;
      } else if (now - n.t_ns > config_.lost_after_ns) {
        poses[d] = n.pose;
        states[d] = DeviceState::lost;
      } else {
        return false;  // wait for this device
      }
    }
  }

  out.t_ns = t;
  out.index = tick_index_;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    DeviceInputStats& st = stats_.device[d];
    if (states[d] == DeviceState::lost) {
      if (!lost_[d]) ++st.lost_events;
      lost_[d] = true;
      if (has_held_[d]) poses[d] = held_[d];
    } else {
      if (lost_[d]) ++st.recovered_events;
      lost_[d] = false;
      held_[d] = poses[d];
      has_held_[d] = true;
    }
    if (states[d] == DeviceState::extrapolated) ++st.extrapolated_ticks;
    rings_[d].drop_oldest(keep_from[d]);
  }
  out.poses = poses;
  out.state = states;
  ++tick_index_;
  ++stats_.ticks;
  return true;
}

}  // namespace sparsebody
