#include "model/ik_baseline.hpp"

#include <algorithm>
#include <cmath>

#include "core/device_mounting.hpp"
#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"

namespace sparsebody {
namespace {

Mat3 device_rotation(const FeatureFrame& f, DeviceRole d) {
  Rot6d r;
  for (std::size_t k = 0; k < 6; ++k)
    r[k] = static_cast<double>(f[kRotationOffset + 6 * index(d) + k]);
  return matrix_from_rot6d(r);
}

Vec3 device_position(const FeatureFrame& f, DeviceRole d) {
  const std::size_t o = kPositionOffset + 3 * index(d);
  return {static_cast<double>(f[o]), static_cast<double>(f[o + 1]), static_cast<double>(f[o + 2])};
}

class IkBaseline final : public PoseNetwork {
 public:
  struct State final : NetworkState {
    void reset() noexcept override {}
  };
  std::unique_ptr<NetworkState> make_state() const override { return std::make_unique<State>(); }
  std::size_t parameters() const override { return 0; }

  void step(NetworkState& /*state*/, const ModelWindow& window, const Skeleton& skeleton,
            PoseVector& out) const noexcept override {
    const FeatureFrame& f = window.newest();
    const Quat head(device_rotation(f, DeviceRole::head));
    Vec3 forward = head * Vec3::UnitZ();
    forward.y() = 0.0;
    const double yaw = forward.norm() > 1e-6 ? std::atan2(forward.x(), forward.z()) : 0.0;
    MotionFrame m;
    m.local_rotations[0] = axis_angle(Vec3::UnitY(), yaw);
    m.local_rotations[index(Joint::head)] = (m.local_rotations[0].conjugate() * head).normalized();
    JointPoses p = forward_kinematics(skeleton, m);
    // Anchor on the headset so the arm targets are in the same frame as the FK.
    const Vec3 shift = device_position(f, DeviceRole::head) -
                       (p[index(Joint::head)] * default_device_offset(DeviceRole::head)).position;
    for (auto side : {DeviceRole::left_hand, DeviceRole::right_hand}) {
      const bool left = side == DeviceRole::left_hand;
      const std::size_t shoulder = index(left ? Joint::left_shoulder : Joint::right_shoulder);
      const std::size_t elbow = index(left ? Joint::left_elbow : Joint::right_elbow);
      const std::size_t wrist = index(left ? Joint::left_wrist : Joint::right_wrist);
      const Quat hand(device_rotation(f, side));
      const Vec3 target =
          device_position(f, side) - hand * default_device_offset(side).position - shift;
      const Vec3 s = p[shoulder].position;
      const double a = skeleton.offsets[elbow].norm();
      const double b = skeleton.offsets[wrist].norm();
      Vec3 to = target - s;
      const double d = std::clamp(to.norm(), 1e-4, a + b - 1e-4);
      const Vec3 u = to.norm() > 1e-9 ? Vec3(to.normalized()) : Vec3(-Vec3::UnitY());
      // Elbows bend down and a little back, in the plane of shoulder, target and pole.
      const Vec3 pole = m.local_rotations[0] * Vec3(0.0, -1.0, -0.3);
      Vec3 v = pole - pole.dot(u) * u;
      v = v.norm() > 1e-9 ? Vec3(v.normalized()) : Vec3(u.unitOrthogonal());
      const double alpha = std::acos(std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0, 1.0));
      const Vec3 e = s + a * (std::cos(alpha) * u + std::sin(alpha) * v);
      const Vec3 w = s + d * u;
      const Quat parent = p[kJointParents[shoulder]].orientation;
      const Quat upper = (rotation_between((parent * skeleton.offsets[elbow]).normalized(),
                                           (e - s).normalized()) *
                          parent)
                             .normalized();
      const Quat lower =
          (rotation_between((upper * skeleton.offsets[wrist]).normalized(), (w - e).normalized()) *
           upper)
              .normalized();
      m.local_rotations[shoulder] = (parent.conjugate() * upper).normalized();
      m.local_rotations[elbow] = (upper.conjugate() * lower).normalized();
      m.local_rotations[wrist] = (lower.conjugate() * hand).normalized();
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const Rot6d r = rot6d_from_quat(m.local_rotations[j]);
      for (std::size_t k = 0; k < 6; ++k) out[6 * j + k] = static_cast<float>(r[k]);
    }
  }
};

}  // namespace

std::unique_ptr<PoseNetwork> make_ik_baseline() {
  return std::make_unique<IkBaseline>();
}

}  // namespace sparsebody
