// Plain geometry of the API: no Eigen in the public headers, so a program's own Eigen (or
// none), its -march and its alignment settings never meet the library's. The world frame is the
// input samples' frame: right-handed, Y up, metres. Quaternions are unit, Hamilton, stored w first
// as in the device log.
#pragma once

namespace sparsebody::api {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

struct Pose {
  Vec3 position;
  Quat orientation;
};

}  // namespace sparsebody::api
