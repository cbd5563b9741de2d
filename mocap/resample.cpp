#include "mocap/resample.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"

namespace sparsebody {

MotionPose motion_pose_at(const Motion& motion, TimeNs t_ns) {
  MotionPose p;
  p.frame = sample_motion(motion, ns_to_seconds(t_ns));
  forward_kinematics(motion.skeleton, p.frame, p.world);
  return p;
}

MotionFrame sample_motion(const Motion& motion, double t_seconds) {
  const std::size_t n = motion.frames.size();
  if (n == 0) return {};
  const double u = std::clamp(t_seconds * motion.frame_rate, 0.0, static_cast<double>(n - 1));
  const auto i = std::min(static_cast<std::size_t>(u), n - 1);
  if (i + 1 >= n) return motion.frames[n - 1];
  const double a = u - static_cast<double>(i);
  const MotionFrame& f0 = motion.frames[i];
  const MotionFrame& f1 = motion.frames[i + 1];
  MotionFrame out;
  out.root_position = (1.0 - a) * f0.root_position + a * f1.root_position;
  for (std::size_t j = 0; j < kJointCount; ++j)
    out.local_rotations[j] = slerp(f0.local_rotations[j], f1.local_rotations[j], a);
  return out;
}

Motion resample_motion(const Motion& motion, double rate_hz) {
  Motion out;
  out.skeleton = motion.skeleton;
  out.frame_rate = rate_hz;
  if (motion.frames.empty()) return out;
  // A hair of tolerance so that an exact multiple of the period keeps its last frame.
  const double duration = motion.duration_seconds();
  const auto count = static_cast<std::size_t>(std::floor(duration * rate_hz + 1e-6)) + 1;
  out.frames.reserve(count);
  for (std::size_t k = 0; k < count; ++k)
    out.frames.push_back(sample_motion(motion, static_cast<double>(k) / rate_hz));
  return out;
}

}  // namespace sparsebody
