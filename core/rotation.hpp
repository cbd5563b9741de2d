// Rotation representations shared by every stage: quaternion, matrix and the 6D form
// of product.md ([R00, R10, R20, R01, R11, R21]: the first two columns).
#pragma once

#include <array>

#include "core/pose.hpp"

namespace sparsebody {

using Rot6d = std::array<double, 6>;

Rot6d rot6d_from_matrix(const Mat3& r);
Rot6d rot6d_from_quat(const Quat& q);

// Gram-Schmidt: normalise column 0, remove its component from column 1, normalise,
// third column = cross product. Degenerate input (zero or parallel columns) yields
// the identity, so a garbage network output can never produce NaN downstream.
Mat3 matrix_from_rot6d(const Rot6d& v);
Quat quat_from_rot6d(const Rot6d& v);

// Shortest-path spherical interpolation (handles q and -q).
Quat slerp(const Quat& a, const Quat& b, double t);

// Geodesic angle between two rotations in radians, in [0, pi].
double angle_between(const Quat& a, const Quat& b);

// Rotation about a unit axis, angle in radians.
Quat axis_angle(const Vec3& axis, double angle);

// Rotation taking unit vector `from` to unit vector `to` by the shortest arc.
Quat rotation_between(const Vec3& from, const Vec3& to);

// Weighted mean of nearby rotations (sign-aligned normalised sum): accurate when the
// inputs are clustered, which is how retargeting uses it.
class QuatAverager {
 public:
  void add(const Quat& q, double weight);
  bool empty() const { return total_weight_ <= 0.0; }
  Quat mean() const;

 private:
  Eigen::Vector4d sum_ = Eigen::Vector4d::Zero();
  double total_weight_ = 0.0;
};

}  // namespace sparsebody
