#include "core/skeleton.hpp"

#include <gtest/gtest.h>

namespace sparsebody {
namespace {

TEST(Skeleton, ParentsPrecedeChildrenAndNamesMatchSmplOrder) {
  EXPECT_EQ(kJointParents[0], -1);
  for (std::size_t i = 1; i < kJointCount; ++i) EXPECT_LT(kJointParents[i], static_cast<int>(i));
  EXPECT_EQ(kJointNames[index(Joint::head)], "head");
  EXPECT_EQ(index(Joint::head), 15u);
  EXPECT_EQ(index(Joint::left_wrist), 20u);
  EXPECT_EQ(joint_from_name("right_collar"), Joint::right_collar);
  EXPECT_FALSE(joint_from_name("tail").has_value());
}

TEST(Skeleton, StandardIsAnUprightTPoseFacingPlusZ) {
  const auto p = Skeleton::standard().rest_positions();
  EXPECT_GT(p[index(Joint::head)].y(), p[index(Joint::neck)].y());
  EXPECT_GT(p[index(Joint::left_wrist)].x(), 0.6);  // subject's left is +X
  EXPECT_LT(p[index(Joint::right_wrist)].x(), -0.6);
  EXPECT_GT(p[index(Joint::left_foot)].z(), p[index(Joint::left_ankle)].z());  // toes forward
  EXPECT_NEAR(Skeleton::standard().head_height(), 1.499, 0.01);
}

TEST(Skeleton, ScalesUniformlyToAHeadHeight) {
  const Skeleton s = Skeleton::standard().scaled_to_head_height(1.8);
  EXPECT_NEAR(s.head_height(), 1.8, 1e-12);
  const double k = 1.8 / Skeleton::standard().head_height();
  EXPECT_NEAR(s.offsets[index(Joint::left_elbow)].norm(),
              k * Skeleton::standard().offsets[index(Joint::left_elbow)].norm(), 1e-12);
}

}  // namespace
}  // namespace sparsebody
