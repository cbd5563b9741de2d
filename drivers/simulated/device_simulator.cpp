#include "drivers/simulated/device_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "core/random.hpp"

namespace sparsebody {

SimulatorSettings default_simulator_settings() {
  SimulatorSettings s;
  for (auto& d : s.devices) {
    d.position_noise_m = 0.001;
    d.rotation_noise_rad = 0.5 * std::numbers::pi / 180.0;
    d.jitter_ns = 1e6;
    d.dropout_fraction = 0.002;
    d.dropout_mean_samples = 3.0;
  }
  for (std::size_t d = 0; d < kDeviceCount; ++d)
    s.devices[d].offset = default_device_offset(static_cast<DeviceRole>(d));
  s.devices[index(DeviceRole::head)].rate_hz = 90.0;
  return s;
}

namespace {

// Joint world pose at an arbitrary time, interpolated between the bracketing frames.
Pose joint_pose_at(const std::vector<JointPoses>& fk, double rate, Joint joint, double t) {
  const std::size_t n = fk.size();
  const double u = std::clamp(t * rate, 0.0, static_cast<double>(n - 1));
  const auto i = std::min(static_cast<std::size_t>(u), n - 1);
  const Pose& a = fk[i][index(joint)];
  if (i + 1 >= n) return a;
  const Pose& b = fk[i + 1][index(joint)];
  const double w = u - static_cast<double>(i);
  return {(1.0 - w) * a.position + w * b.position, slerp(a.orientation, b.orientation, w)};
}

}  // namespace

std::vector<DeviceSample> simulate_devices(const Motion& motion,
                                           const SimulatorSettings& settings) {
  std::vector<DeviceSample> out;
  if (motion.frames.empty()) return out;
  std::vector<JointPoses> fk(motion.frames.size());
  for (std::size_t f = 0; f < motion.frames.size(); ++f)
    forward_kinematics(motion.skeleton, motion.frames[f], fk[f]);
  const double duration = motion.duration_seconds();

  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const DeviceSimSettings& s = settings.devices[d];
    const auto role = static_cast<DeviceRole>(d);
    Random rng(settings.seed * 0x100000001b3ULL + d + 1);
    const double period = 1.0 / s.rate_hz;
    const double phase = rng.uniform() * period;  // devices are not phase-locked
    const double jitter_limit = 0.45 * period * 1e9;
    const double end_probability = 1.0 / std::max(1.0, s.dropout_mean_samples);
    const double f = std::clamp(s.dropout_fraction, 0.0, 0.99);
    const double start_probability = f * end_probability / (1.0 - f);
    bool dropped = false;
    for (std::size_t k = 0;; ++k) {
      const double t = phase + static_cast<double>(k) * period;
      if (t > duration) break;
      dropped = dropped ? rng.uniform() >= end_probability : rng.uniform() < start_probability;
      const double jitter = std::clamp(rng.normal() * s.jitter_ns, -jitter_limit, jitter_limit);
      const Vec3 pos_noise(rng.normal(), rng.normal(), rng.normal());
      const Vec3 rot_noise(rng.normal(), rng.normal(), rng.normal());
      if (dropped) continue;
      Pose pose = joint_pose_at(fk, motion.frame_rate, device_joint(role), t) * s.offset;
      pose.position += pos_noise * s.position_noise_m;
      const Vec3 rv = rot_noise * s.rotation_noise_rad;
      if (rv.norm() > 0.0) pose.orientation = pose.orientation * axis_angle(rv, rv.norm());
      pose.orientation.normalize();
      DeviceSample sample;
      sample.t_ns = static_cast<TimeNs>(std::llround(t * 1e9 + jitter + s.clock_offset_ns));
      sample.device = role;
      sample.pose = pose;
      out.push_back(sample);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const DeviceSample& a, const DeviceSample& b) { return a.t_ns < b.t_ns; });
  return out;
}

}  // namespace sparsebody
