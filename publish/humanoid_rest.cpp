#include "publish/humanoid_rest.hpp"

namespace sparsebody {

namespace {

struct Bone {
  int child = -1;  // -1: the reference fixes no bone of this joint
  Vec3 direction = Vec3::Zero();
};

// Our frame: +Y up, the body facing +Z, its left at +X.
Bone reference_bone(Joint j) {
  const Vec3 up(0, 1, 0), down(0, -1, 0), left(1, 0, 0), right(-1, 0, 0);
  switch (j) {
    case Joint::left_hip: return {static_cast<int>(index(Joint::left_knee)), down};
    case Joint::right_hip: return {static_cast<int>(index(Joint::right_knee)), down};
    case Joint::left_knee: return {static_cast<int>(index(Joint::left_ankle)), down};
    case Joint::right_knee: return {static_cast<int>(index(Joint::right_ankle)), down};
    case Joint::spine1: return {static_cast<int>(index(Joint::spine2)), up};
    case Joint::spine2: return {static_cast<int>(index(Joint::spine3)), up};
    case Joint::spine3: return {static_cast<int>(index(Joint::neck)), up};
    case Joint::neck: return {static_cast<int>(index(Joint::head)), up};
    case Joint::left_collar: return {static_cast<int>(index(Joint::left_shoulder)), left};
    case Joint::right_collar: return {static_cast<int>(index(Joint::right_shoulder)), right};
    case Joint::left_shoulder: return {static_cast<int>(index(Joint::left_elbow)), left};
    case Joint::right_shoulder: return {static_cast<int>(index(Joint::right_elbow)), right};
    case Joint::left_elbow: return {static_cast<int>(index(Joint::left_wrist)), left};
    case Joint::right_elbow: return {static_cast<int>(index(Joint::right_wrist)), right};
    default: return {};
  }
}

}  // namespace

Vec3 humanoid_reference_direction(Joint j) noexcept { return reference_bone(j).direction; }
int humanoid_bone_child(Joint j) noexcept { return reference_bone(j).child; }

void humanoid_rest_corrections(const Skeleton& skeleton, RestCorrections& out) noexcept {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    out[j] = Quat::Identity();
    const Bone b = reference_bone(static_cast<Joint>(j));
    if (b.child < 0) continue;
    // Rest orientations are identity, so the child's offset is the bone's rest direction.
    const Vec3 ours = skeleton.offsets[static_cast<std::size_t>(b.child)];
    if (ours.norm() < 1e-9) continue;
    out[j] = Quat::FromTwoVectors(b.direction, ours);
  }
}

}  // namespace sparsebody
