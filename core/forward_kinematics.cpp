#include "core/forward_kinematics.hpp"

namespace sparsebody {

void forward_kinematics(const Skeleton& skeleton, const MotionFrame& frame, JointPoses& out) {
  out[0] = {frame.root_position, frame.local_rotations[0].normalized()};
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const Pose& parent = out[kJointParents[i]];
    out[i].position = parent.transform_point(skeleton.offsets[i]);
    out[i].orientation = (parent.orientation * frame.local_rotations[i]).normalized();
  }
}

}  // namespace sparsebody
