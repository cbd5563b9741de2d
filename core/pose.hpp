// Rigid pose: position in metres, unit quaternion (Hamilton; Eigen stores x,y,z,w in
// memory but our files write w,x,y,z - construct with Quat(w, x, y, z)).
#pragma once

#include <Eigen/Geometry>

namespace sparsebody {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();

  Vec3 transform_point(const Vec3& p) const { return position + orientation * p; }
  Pose operator*(const Pose& child) const {
    return {transform_point(child.position), orientation * child.orientation};
  }
};

}  // namespace sparsebody
