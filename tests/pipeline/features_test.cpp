#include "pipeline/features.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "../support/offline_alignment.hpp"
#include "trajectories.hpp"

namespace sparsebody {
namespace {

using testing::constant_angular_velocity;
using testing::constant_velocity;

constexpr double kRate = 60.0;

std::vector<FeatureFrame> features_of(const std::array<testing::Trajectory, kDeviceCount>& traj,
                                      double seconds = 2.0,
                                      VelocitySource velocity = VelocitySource::world) {
  const auto samples = testing::sample_devices(traj, testing::typical_timing(), seconds);
  AlignerConfig config;
  config.rate_hz = kRate;
  const auto aligned = testing::align_offline(samples, config, velocity);
  EXPECT_GT(aligned.frames.size(), 60u);
  return aligned.features;
}

TEST(Features, NormalisedVelocitiesLoseTheSharedHorizontalMotion) {
  // The ablation variant: velocities of the normalised positions. Walking together in x
  // and z cancels; each device's own vertical motion and the rest of the frame remain.
  const Vec3 v0(0.9, 0.1, 1.3), v1(0.9, -0.2, 1.3), v2(0.6, 0.3, 1.0);
  const std::array<testing::Trajectory, kDeviceCount> traj = {
      constant_velocity(Vec3(0, 1.6, 0), v0), constant_velocity(Vec3(0.3, 1.0, 0.2), v1),
      constant_velocity(Vec3(-0.3, 1.1, 0.1), v2)};
  const auto world = features_of(traj);
  const auto norm = features_of(traj, 2.0, VelocitySource::normalised);
  ASSERT_EQ(world.size(), norm.size());
  const Vec3 mean = (v0 + v1 + v2) / 3.0;
  const std::array<Vec3, 3> v = {v0, v1, v2};
  for (std::size_t i = 1; i < norm.size(); ++i)
    for (std::size_t d = 0; d < 3; ++d) {
      const Vec3 want(v[d].x() - mean.x(), v[d].y(), v[d].z() - mean.z());
      for (std::size_t a = 0; a < 3; ++a)
        EXPECT_NEAR(norm[i][kVelocityOffset + 3 * d + a], want[a] / kRate, 1e-6) << i;
    }
  for (std::size_t i = 0; i < norm.size(); ++i)
    for (std::size_t k = 0; k < kFeatureCount; ++k)
      if (k < kVelocityOffset || k >= kRotationOffset) {
        EXPECT_EQ(norm[i][k], world[i][k]);
      }
  EXPECT_EQ(parse_velocity_source("normalised"), VelocitySource::normalised);
  EXPECT_EQ(to_string(VelocitySource::world), "world");
  EXPECT_FALSE(parse_velocity_source("global").has_value());
}

TEST(Features, ColumnNamesFollowTheDocumentedLayout) {
  const auto& n = feature_column_names();
  EXPECT_EQ(n[0], "head_px");
  EXPECT_EQ(n[8], "right_hand_pz");
  EXPECT_EQ(n[9], "head_vx");
  EXPECT_EQ(n[18], "head_r00");
  EXPECT_EQ(n[21], "head_r01");
  EXPECT_EQ(n[24], "left_hand_r00");
  EXPECT_EQ(n[36], "head_dr00");
  EXPECT_EQ(n[53], "right_hand_dr21");
}

TEST(Features, ConstantVelocityGivesExactPerTickVelocityAndNormalisedPositions) {
  const Vec3 v0(0.9, 0.1, 1.3), v1(0.9, -0.2, 1.3), v2(0.9, 0.3, 1.3);
  const auto f = features_of({constant_velocity(Vec3(0, 1.6, 0), v0),
                              constant_velocity(Vec3(0.3, 1.0, 0.2), v1),
                              constant_velocity(Vec3(-0.3, 1.1, 0.1), v2)});
  // First tick: zero velocity, identity dR.
  for (std::size_t k = kVelocityOffset; k < kRotationOffset; ++k) EXPECT_EQ(f[0][k], 0.0f);
  const std::array<Vec3, 3> v = {v0, v1, v2};
  for (std::size_t i = 1; i < f.size(); ++i) {
    for (std::size_t d = 0; d < 3; ++d)
      for (std::size_t a = 0; a < 3; ++a)
        EXPECT_NEAR(f[i][kVelocityOffset + 3 * d + a], v[d][a] / kRate, 1e-6) << i;
    // Horizontal normalisation: all three move together in x and z, so the normalised
    // x and z stay at their offsets from the mean; y is untouched.
    EXPECT_NEAR(f[i][kPositionOffset + 0], 0.0, 1e-5);
    EXPECT_NEAR(f[i][kPositionOffset + 3], 0.3, 1e-5);
    EXPECT_NEAR(f[i][kPositionOffset + 5], 0.1, 1e-5);
    EXPECT_NEAR(f[i][kPositionOffset + 8], 0.0, 1e-5);
  }
  // y is absolute: it follows the head's own climb.
  EXPECT_NEAR(f[60][1] - f[0][1], 0.1 * 60 / kRate, 1e-5);
}

TEST(Features, ConstantAngularVelocityGivesConstantDeltaRotation) {
  const Vec3 axis = Vec3(0.3, 1.0, -0.4).normalized();
  const double w = 2.0;  // rad/s
  const Quat r0 = axis_angle(Vec3(1, 0, 0), 0.4);
  const auto f = features_of({constant_angular_velocity(Vec3(0, 1.6, 0), axis, w, r0),
                              constant_angular_velocity(Vec3(0.3, 1, 0), axis, -w, r0),
                              constant_angular_velocity(Vec3(-0.3, 1, 0), axis, 0.5 * w, r0)});
  const std::array<double, 3> rates = {w, -w, 0.5 * w};
  for (std::size_t d = 0; d < 3; ++d) {
    const Rot6d identity = rot6d_from_quat(Quat::Identity());
    for (std::size_t k = 0; k < 6; ++k)
      EXPECT_EQ(f[0][kAngularVelocityOffset + 6 * d + k], identity[k]);
    const Rot6d expected = rot6d_from_quat(axis_angle(axis, rates[d] / kRate));
    for (std::size_t i = 1; i < f.size(); ++i)
      for (std::size_t k = 0; k < 6; ++k)
        EXPECT_NEAR(f[i][kAngularVelocityOffset + 6 * d + k], expected[k], 1e-6) << d << " " << i;
    // Velocities stay zero: the devices do not move.
    EXPECT_NEAR(f[30][kVelocityOffset + 3 * d], 0.0, 1e-7);
  }
}

TEST(Features, PureYawHasClosedForm6d) {
  const double yaw_rate = 1.5;  // rad/s about +Y
  const auto yaw = [&](double phase) {
    return testing::Trajectory([=](double t) {
      return Pose{Vec3(0, 1.5, 0), axis_angle(Vec3::UnitY(), phase + yaw_rate * t)};
    });
  };
  const auto samples =
      testing::sample_devices({yaw(0.0), yaw(1.0), yaw(-2.0)}, testing::typical_timing(), 2.0);
  AlignerConfig config;
  config.rate_hz = kRate;
  const auto aligned = testing::align_offline(samples, config);
  const auto& f = aligned.features;
  const double step = yaw_rate / kRate;
  for (std::size_t i = 1; i < f.size(); ++i) {
    const double t = ns_to_seconds(aligned.frames[i].t_ns);
    const double psi = yaw_rate * t;  // head's yaw at the tick
    // R = Ry(psi): columns (cos, 0, -sin) and (0, 1, 0).
    EXPECT_NEAR(f[i][kRotationOffset + 0], std::cos(psi), 1e-6);
    EXPECT_NEAR(f[i][kRotationOffset + 2], -std::sin(psi), 1e-6);
    EXPECT_NEAR(f[i][kRotationOffset + 4], 1.0, 1e-6);
    // dR = Ry(step) for every device.
    for (std::size_t d = 0; d < 3; ++d) {
      EXPECT_NEAR(f[i][kAngularVelocityOffset + 6 * d + 0], std::cos(step), 1e-6);
      EXPECT_NEAR(f[i][kAngularVelocityOffset + 6 * d + 2], -std::sin(step), 1e-6);
      EXPECT_NEAR(f[i][kAngularVelocityOffset + 6 * d + 1], 0.0, 1e-6);
      EXPECT_NEAR(f[i][kAngularVelocityOffset + 6 * d + 4], 1.0, 1e-6);
    }
  }
}

TEST(Features, ALostDeviceRestartsItsVelocityHistory) {
  FeatureExtractor x;
  AlignedFrame a;
  a.index = 0;
  FeatureFrame f;
  x.compute(a, f);
  AlignedFrame b = a;
  b.index = 1;
  b.poses[1].position = Vec3(1, 0, 0);
  b.state[1] = DeviceState::lost;
  x.compute(b, f);
  EXPECT_EQ(f[kVelocityOffset + 3], 0.0f);  // lost: no velocity
  AlignedFrame c = b;
  c.index = 2;
  c.state[1] = DeviceState::interpolated;
  c.poses[1].position = Vec3(1.5, 0, 0);
  x.compute(c, f);
  EXPECT_EQ(f[kVelocityOffset + 3], 0.0f);  // first tick back: no jump from the held pose
  AlignedFrame d = c;
  d.index = 3;
  d.poses[1].position = Vec3(1.6, 0, 0);
  x.compute(d, f);
  EXPECT_NEAR(f[kVelocityOffset + 3], 0.1, 1e-6);
}

}  // namespace
}  // namespace sparsebody
