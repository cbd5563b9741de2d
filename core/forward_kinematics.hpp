// Forward kinematics of the canonical skeleton: local rotations -> world poses.
#pragma once

#include <array>

#include "core/motion.hpp"

namespace sparsebody {

using JointPoses = std::array<Pose, kJointCount>;

// World pose of every joint. Allocation-free.
void forward_kinematics(const Skeleton& skeleton, const MotionFrame& frame, JointPoses& out);

inline JointPoses forward_kinematics(const Skeleton& skeleton, const MotionFrame& frame) {
  JointPoses out;
  forward_kinematics(skeleton, frame, out);
  return out;
}

}  // namespace sparsebody
