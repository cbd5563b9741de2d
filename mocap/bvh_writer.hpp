// BVH export of canonical motion: the 22 joints under product.md's names, pelvis with
// 6 channels, the rest with 3 (Z X Y rotation order), End Sites on the leaves.
#pragma once

#include <array>
#include <string>

#include "core/motion.hpp"
#include "core/result.hpp"
#include "mocap/length_units.hpp"

namespace sparsebody {

std::string format_bvh(const Motion& motion, LengthUnit unit = LengthUnit::centimetres);
// The pieces of format_bvh, for a file written as frames arrive (publish/bvh_recorder):
// the hierarchy section ("HIERARCHY" to its closing brace), then one line per frame.
std::string format_bvh_hierarchy(const Skeleton& skeleton, LengthUnit unit);
class BvhFrameFormatter {
 public:
  explicit BvhFrameFormatter(LengthUnit unit);
  // Appends the frame's channel values and a newline. Euler angles are kept near the
  // previous frame's, so the formatter is one per file.
  void append(const MotionFrame& frame, std::string& out);

 private:
  double scale_;
  std::array<std::size_t, kJointCount> order_{};  // hierarchy (depth-first) order
  std::array<Vec3, kJointCount> previous_;
};

Status write_bvh_file(const std::string& path, const Motion& motion,
                      LengthUnit unit = LengthUnit::centimetres);

// Z-X-Y Euler angles (radians) of q, R = Rz(z) Rx(x) Ry(y), chosen closest to
// `previous` so that exported curves do not jump by 360 degrees.
Vec3 euler_zxy(const Quat& q, const Vec3& previous);

}  // namespace sparsebody
