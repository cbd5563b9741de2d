// What a humanoid receiver's reference pose is, and how ours differs from it.
//
// VMC receivers apply local rotations to an avatar whose bones, at identity, stand in the
// humanoid T-pose: spine, neck and head straight up, arms straight out sideways, legs
// straight down (a VRM0-normalised avatar; protocol-facts.md §1.6). Our canonical rest
// pose (core/skeleton.hpp) is SMPL's, which is a T-pose only roughly: its neck-to-head bone
// leans forward about 36 degrees, the collar bones rise about 20, thighs splay about 5 and
// shins lean back about 6. Sending our local rotations unchanged would carry those
// differences onto the avatar (a head tipped back by the neck's lean, raised shoulders).
//
// So each joint j whose bone (to its main child) the reference pose fixes gets the
// smallest rotation C_j taking the reference direction onto our rest direction. The
// avatar's bone frame is A_j = W_j * C_j (W_j our world orientation), so its bone points
// exactly where ours does in the world, with our twist about it; locally that is
// C_parent^-1 * R_j * C_j, and the bone's offset in its parent's frame C_parent^-1 * o_j.
// Joints the reference does not fix (the pelvis, the feet, the hands, the head: their own
// orientation is what matters) have C = identity.
#pragma once

#include <array>

#include "core/skeleton.hpp"

namespace sparsebody {

using RestCorrections = std::array<Quat, kJointCount>;

// C_j for the rest pose of `skeleton` (a joint with a zero-length bone gets identity).
void humanoid_rest_corrections(const Skeleton& skeleton, RestCorrections& out) noexcept;

// The reference pose's direction of joint j's bone, in our frame (zero where the
// reference fixes none), and the child that bone points at.
Vec3 humanoid_reference_direction(Joint j) noexcept;
int humanoid_bone_child(Joint j) noexcept;

}  // namespace sparsebody
