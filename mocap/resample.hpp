// Resampling canonical motion to another frame rate (slerp rotations, lerp root).
#pragma once

#include "core/forward_kinematics.hpp"
#include "core/motion.hpp"
#include "core/time.hpp"

namespace sparsebody {

// Interpolated pose at time t seconds from the first frame (clamped to the take).
MotionFrame sample_motion(const Motion& motion, double t_seconds);

// The ground truth of a tick of simulated devices: the motion at the tick's timestamp
// (simulated timestamps are motion time, plus jitter and any clock offset), with its world
// joint poses. The evaluation and the dataset export score and train against it.
struct MotionPose {
  MotionFrame frame;
  JointPoses world;
};
MotionPose motion_pose_at(const Motion& motion, TimeNs t_ns);

// Frames at k / rate for every k with k / rate within the take.
Motion resample_motion(const Motion& motion, double rate_hz);

}  // namespace sparsebody
