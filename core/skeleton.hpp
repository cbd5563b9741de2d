// The canonical 22-joint body (SMPL joint order and names). Every stage speaks it:
// retargeted mocap, the network's outputs, the publishers.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "core/conventions.hpp"
#include "core/pose.hpp"

namespace sparsebody {

enum class Joint : std::size_t {
  pelvis,
  left_hip,
  right_hip,
  spine1,
  left_knee,
  right_knee,
  spine2,
  left_ankle,
  right_ankle,
  spine3,
  left_foot,
  right_foot,
  neck,
  left_collar,
  right_collar,
  head,
  left_shoulder,
  right_shoulder,
  left_elbow,
  right_elbow,
  left_wrist,
  right_wrist,
};

constexpr std::size_t index(Joint j) {
  return static_cast<std::size_t>(j);
}

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",     "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",     "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",       "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist"};

// Parent index of each joint; -1 for the pelvis. Parents always precede children.
inline constexpr std::array<int, kJointCount> kJointParents = {
    -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};

std::optional<Joint> joint_from_name(std::string_view name);

// Rest offsets of each joint from its parent in the T-pose (identity local rotations,
// facing +Z, Y up, subject's left = +X), in metres. The pelvis offset is unused.
struct Skeleton {
  std::array<Vec3, kJointCount> offsets;

  // Approximate SMPL neutral proportions (head joint about 1.5 m above the feet).
  static Skeleton standard();

  // Rest-pose joint positions with the pelvis at the origin.
  std::array<Vec3, kJointCount> rest_positions() const;

  // Height of the head joint above the lowest foot joint in the rest pose.
  double head_height() const;

  // Uniformly scaled copy whose head_height() equals `target_head_height` metres.
  Skeleton scaled_to_head_height(double target_head_height) const;
};

}  // namespace sparsebody
