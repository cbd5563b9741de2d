#include "core/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace sparsebody {

Rot6d rot6d_from_matrix(const Mat3& r) {
  return {r(0, 0), r(1, 0), r(2, 0), r(0, 1), r(1, 1), r(2, 1)};
}

Rot6d rot6d_from_quat(const Quat& q) {
  return rot6d_from_matrix(q.normalized().toRotationMatrix());
}

Mat3 matrix_from_rot6d(const Rot6d& v) {
  const Vec3 a(v[0], v[1], v[2]);
  const Vec3 b(v[3], v[4], v[5]);
  constexpr double kTiny = 1e-12;
  const double a_norm = a.norm();
  if (!(a_norm > kTiny)) return Mat3::Identity();
  const Vec3 c0 = a / a_norm;
  const Vec3 b_orth = b - c0.dot(b) * c0;
  const double b_norm = b_orth.norm();
  if (!(b_norm > kTiny)) return Mat3::Identity();
  const Vec3 c1 = b_orth / b_norm;
  Mat3 r;
  r.col(0) = c0;
  r.col(1) = c1;
  r.col(2) = c0.cross(c1);
  return r;
}

Quat quat_from_rot6d(const Rot6d& v) {
  return Quat(matrix_from_rot6d(v)).normalized();
}

Quat slerp(const Quat& a, const Quat& b, double t) {
  return a.slerp(t, b).normalized();
}

double angle_between(const Quat& a, const Quat& b) {
  // atan2 of the relative rotation keeps full precision near zero, where acos of the
  // dot product would lose half the digits.
  const Quat d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

Quat axis_angle(const Vec3& axis, double angle) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

Quat rotation_between(const Vec3& from, const Vec3& to) {
  return Quat::FromTwoVectors(from, to).normalized();
}

void QuatAverager::add(const Quat& q, double weight) {
  Eigen::Vector4d v = q.normalized().coeffs();
  if (total_weight_ > 0.0 && v.dot(sum_) < 0.0) v = -v;
  sum_ += weight * v;
  total_weight_ += weight;
}

Quat QuatAverager::mean() const {
  if (empty() || sum_.norm() <= 0.0) return Quat::Identity();
  Quat q;
  q.coeffs() = sum_.normalized();
  return q;
}

}  // namespace sparsebody
