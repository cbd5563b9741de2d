#include "mocap/bvh_writer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "mocap/bvh_reader.hpp"
#include "mocap/demo_motion.hpp"
#include "mocap/retarget.hpp"

namespace sparsebody {
namespace {

TEST(EulerZxy, ReproducesTheRotationAndStaysContinuous) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  Vec3 prev = Vec3::Zero();
  for (int k = 0; k < 2000; ++k) {
    const Quat q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Vec3 e = euler_zxy(q, prev);
    const Quat back = axis_angle(Vec3::UnitZ(), e.z()) * axis_angle(Vec3::UnitX(), e.x()) *
                      axis_angle(Vec3::UnitY(), e.y());
    EXPECT_LT(angle_between(q, back), 1e-9);
  }
  // A slow spin about Y through 720 degrees never jumps.
  prev = Vec3::Zero();
  for (int k = 1; k <= 720; ++k) {
    const Vec3 e = euler_zxy(axis_angle(Vec3::UnitY(), k * M_PI / 180.0), prev);
    EXPECT_LT((e - prev).norm(), 2.0 * M_PI / 180.0) << k;
    prev = e;
  }
  EXPECT_NEAR(prev.y(), 4.0 * M_PI, 1e-9);
}

TEST(BvhWriter, CanonicalRoundTripIsExact) {
  const Motion m = make_demo_motion(3.0, 60.0);
  auto doc = parse_bvh(format_bvh(m, LengthUnit::centimetres), "demo.bvh");
  ASSERT_TRUE(doc.ok()) << doc.error().message;
  auto r = retarget_to_canonical(doc.value());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().report.scheme, "sparsebody");
  EXPECT_EQ(r.value().report.unit, LengthUnit::centimetres);
  EXPECT_TRUE(r.value().report.filled.empty());
  const Motion& back = r.value().motion;
  ASSERT_EQ(back.frames.size(), m.frames.size());
  EXPECT_NEAR(back.frame_rate, 60.0, 1e-6);
  for (std::size_t j = 1; j < kJointCount; ++j)
    EXPECT_LT((back.skeleton.offsets[j] - m.skeleton.offsets[j]).norm(), 1e-7) << kJointNames[j];
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    const JointPoses a = forward_kinematics(m.skeleton, m.frames[f]);
    const JointPoses b = forward_kinematics(back.skeleton, back.frames[f]);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_LT((a[j].position - b[j].position).norm(), 1e-6);
      EXPECT_LT(angle_between(a[j].orientation, b[j].orientation), 1e-6);
    }
  }
}

TEST(BvhWriter, WritesUnitsAndProductNames) {
  const Motion m = make_demo_motion(1.0, 30.0);
  const std::string metres = format_bvh(m, LengthUnit::metres);
  EXPECT_NE(metres.find("ROOT pelvis"), std::string::npos);
  EXPECT_NE(metres.find("JOINT right_wrist"), std::string::npos);
  EXPECT_NE(metres.find("Frames: 31"), std::string::npos);
  auto doc = parse_bvh(metres, "m.bvh");
  ASSERT_TRUE(doc.ok());
  EXPECT_EQ(detect_units(doc.value()), LengthUnit::metres);
}

}  // namespace
}  // namespace sparsebody
