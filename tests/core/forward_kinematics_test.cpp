#include "core/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "core/rotation.hpp"

namespace sparsebody {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

TEST(ForwardKinematics, IdentityPoseGivesRestPositionsAtTheRoot) {
  const Skeleton s = Skeleton::standard();
  MotionFrame f;
  f.root_position = Vec3(1, 2, 3);
  const JointPoses poses = forward_kinematics(s, f);
  const auto rest = s.rest_positions();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_LT((poses[i].position - (rest[i] + Vec3(1, 2, 3))).norm(), 1e-12) << kJointNames[i];
    EXPECT_TRUE(poses[i].orientation.isApprox(Quat::Identity()));
  }
}

TEST(ForwardKinematics, HandComputedArmChain) {
  // A toy skeleton: every offset 1 m along +X, so positions can be worked out by hand.
  Skeleton s;
  for (auto& o : s.offsets) o = Vec3::UnitX();
  MotionFrame f;
  // Root turned 90 degrees about Y: its +X becomes -Z.
  f.local_rotations[index(Joint::pelvis)] = axis_angle(Vec3::UnitY(), kHalfPi);
  // Left shoulder bent 90 degrees about Z: the elbow's +X becomes +Y in the shoulder frame.
  f.local_rotations[index(Joint::left_shoulder)] = axis_angle(Vec3::UnitZ(), kHalfPi);
  const JointPoses p = forward_kinematics(s, f);
  // pelvis -> spine1 -> spine2 -> spine3 -> left_collar -> left_shoulder: 5 bones along
  // the root's +X, i.e. world -Z.
  EXPECT_LT((p[index(Joint::left_shoulder)].position - Vec3(0, 0, -5)).norm(), 1e-12);
  // Elbow: one bone along the shoulder's rotated +X = world +Y.
  EXPECT_LT((p[index(Joint::left_elbow)].position - Vec3(0, 1, -5)).norm(), 1e-12);
  EXPECT_LT((p[index(Joint::left_wrist)].position - Vec3(0, 2, -5)).norm(), 1e-12);
  // The wrist's world orientation is root * shoulder.
  const Quat expected = axis_angle(Vec3::UnitY(), kHalfPi) * axis_angle(Vec3::UnitZ(), kHalfPi);
  EXPECT_LT(angle_between(p[index(Joint::left_wrist)].orientation, expected), 1e-12);
  // The right arm is untouched by the left shoulder.
  EXPECT_LT((p[index(Joint::right_wrist)].position - Vec3(0, 0, -7)).norm(), 1e-12);
}

}  // namespace
}  // namespace sparsebody
