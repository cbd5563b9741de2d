// BVH export of canonical motion: the 22 joints under product.md's names, pelvis with
// 6 channels, the rest with 3 (Z X Y rotation order), End Sites on the leaves.
#pragma once

#include <string>

#include "core/motion.hpp"
#include "core/result.hpp"
#include "mocap/length_units.hpp"

namespace sparsebody {

std::string format_bvh(const Motion& motion, LengthUnit unit = LengthUnit::centimetres);
Status write_bvh_file(const std::string& path, const Motion& motion,
                      LengthUnit unit = LengthUnit::centimetres);

// Z-X-Y Euler angles (radians) of q, R = Rz(z) Rx(x) Ry(y), chosen closest to
// `previous` so that exported curves do not jump by 360 degrees.
Vec3 euler_zxy(const Quat& q, const Vec3& previous);

}  // namespace sparsebody
