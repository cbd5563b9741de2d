#include "core/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace sparsebody {
namespace {

Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Quat q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

TEST(Rot6d, LayoutIsFirstTwoColumnsColumnMajor) {
  // 90 degrees about Z maps X to Y and Y to -X.
  const Rot6d v = rot6d_from_quat(axis_angle(Vec3::UnitZ(), std::numbers::pi / 2));
  const Rot6d expected = {0, 1, 0, -1, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(v[i], expected[i], 1e-12) << i;
}

TEST(Rot6d, RoundTripThroughMatrixAndQuaternion) {
  std::mt19937 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const Quat q = random_quat(rng);
    const Quat back = quat_from_rot6d(rot6d_from_quat(q));
    EXPECT_LT(angle_between(q, back), 1e-9);
    const Mat3 m = q.toRotationMatrix();
    EXPECT_LT((matrix_from_rot6d(rot6d_from_matrix(m)) - m).norm(), 1e-12);
  }
}

TEST(Rot6d, GramSchmidtOrthonormalisesPerturbedInput) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.2);
  for (int k = 0; k < 200; ++k) {
    Rot6d v = rot6d_from_quat(random_quat(rng));
    for (double& x : v) x = 1.7 * x + n(rng);
    const Mat3 r = matrix_from_rot6d(v);
    EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    // Column 0 keeps the direction of the first 6D vector.
    const Vec3 a(v[0], v[1], v[2]);
    EXPECT_LT((r.col(0) - a.normalized()).norm(), 1e-12);
  }
}

TEST(Rot6d, DegenerateInputDecodesToIdentity) {
  EXPECT_TRUE(matrix_from_rot6d({0, 0, 0, 0, 1, 0}).isIdentity());
  EXPECT_TRUE(matrix_from_rot6d({1, 0, 0, 2, 0, 0}).isIdentity());  // parallel columns
  const double nan = std::nan("");
  EXPECT_TRUE(matrix_from_rot6d({nan, 0, 0, 0, 1, 0}).isIdentity());
}

TEST(Slerp, EndpointsMidpointAndShortestPath) {
  const Quat a = Quat::Identity();
  const Quat b = axis_angle(Vec3::UnitY(), 1.0);
  EXPECT_LT(angle_between(slerp(a, b, 0.0), a), 1e-12);
  EXPECT_LT(angle_between(slerp(a, b, 1.0), b), 1e-12);
  EXPECT_NEAR(angle_between(slerp(a, b, 0.5), a), 0.5, 1e-12);
  // -b is the same rotation; slerp must not take the long way round.
  const Quat nb(-b.w(), -b.x(), -b.y(), -b.z());
  EXPECT_NEAR(angle_between(slerp(a, nb, 0.5), a), 0.5, 1e-12);
}

TEST(QuatAverager, AveragesSignFlippedClusters) {
  QuatAverager avg;
  const Quat q = axis_angle(Vec3(1, 2, 3), 0.8);
  avg.add(q * axis_angle(Vec3::UnitX(), 0.01), 1.0);
  const Quat r = q * axis_angle(Vec3::UnitX(), -0.01);
  avg.add(Quat(-r.w(), -r.x(), -r.y(), -r.z()), 1.0);
  EXPECT_LT(angle_between(avg.mean(), q), 1e-6);
  EXPECT_TRUE(QuatAverager().mean().isApprox(Quat::Identity()));
}

TEST(RotationBetween, MapsFromOntoTo) {
  const Vec3 from = Vec3(1, 2, -1).normalized();
  const Vec3 to = Vec3(-3, 0.5, 2).normalized();
  EXPECT_LT((rotation_between(from, to) * from - to).norm(), 1e-12);
}

}  // namespace
}  // namespace sparsebody
