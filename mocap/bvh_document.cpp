#include "mocap/bvh_document.hpp"

#include <cmath>
#include <numbers>

namespace sparsebody {

int BvhDocument::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Pose BvhDocument::local_pose(std::size_t joint, std::span<const double> frame) const {
  const BvhJoint& j = joints[joint];
  Pose p;
  p.position = j.offset;
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const double v = frame[j.first_channel + c];
    switch (j.channels[c]) {
      case BvhChannel::x_position:
        p.position.x() = v;
        break;
      case BvhChannel::y_position:
        p.position.y() = v;
        break;
      case BvhChannel::z_position:
        p.position.z() = v;
        break;
      case BvhChannel::x_rotation:
        p.orientation = p.orientation * Quat(Eigen::AngleAxisd(v * kDeg, Vec3::UnitX()));
        break;
      case BvhChannel::y_rotation:
        p.orientation = p.orientation * Quat(Eigen::AngleAxisd(v * kDeg, Vec3::UnitY()));
        break;
      case BvhChannel::z_rotation:
        p.orientation = p.orientation * Quat(Eigen::AngleAxisd(v * kDeg, Vec3::UnitZ()));
        break;
    }
  }
  p.orientation.normalize();
  return p;
}

void BvhDocument::world_poses(std::span<const double> frame, std::vector<Pose>& out) const {
  out.resize(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Pose local = local_pose(i, frame);
    out[i] = joints[i].parent < 0 ? local : out[joints[i].parent] * local;
  }
}

}  // namespace sparsebody
