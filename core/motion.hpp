// Canonical motion: the 22-joint skeleton animated by per-frame local rotations and a
// root (pelvis) translation, sampled at a fixed rate. Joint 0's rotation is global.
#pragma once

#include <array>
#include <vector>

#include "core/skeleton.hpp"

namespace sparsebody {

struct MotionFrame {
  Vec3 root_position = Vec3::Zero();  // pelvis world position, metres
  std::array<Quat, kJointCount> local_rotations;

  MotionFrame() { local_rotations.fill(Quat::Identity()); }
};

struct Motion {
  Skeleton skeleton = Skeleton::standard();
  double frame_rate = 30.0;  // frames per second
  std::vector<MotionFrame> frames;

  double duration_seconds() const {
    return frames.empty() ? 0.0 : static_cast<double>(frames.size() - 1) / frame_rate;
  }
};

}  // namespace sparsebody
