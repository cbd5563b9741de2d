// What the evaluation runs a model on: one clip's features and headset positions per tick,
// the subject's skeleton, and the ground truth at every tick.
#pragma once

#include <string>
#include <vector>

#include "core/forward_kinematics.hpp"
#include "core/result.hpp"
#include "pipeline/features.hpp"

namespace sparsebody {

struct EvalClip {
  std::string name;
  VelocitySource velocity_source = VelocitySource::world;  // of `features`
  std::string motion;  // label for the per-motion breakdown
  Skeleton skeleton;
  std::vector<FeatureFrame> features;
  std::vector<Vec3> head_device;
  std::vector<std::array<Quat, kJointCount>> truth_rotations;  // joint 0 global
  std::vector<JointPoses> truth_world;
};

// "dataset-2_walk-turn-left_normal_012" -> "walk-turn-left"; other names lose a trailing
// "_<digits>" take number.
std::string motion_label(const std::string& stem);

// The validation clips (or all, with `all`) of a file written by `sparsebody dataset`.
Result<std::vector<EvalClip>> clips_from_dataset(const std::string& path, bool all);

// BVH takes through the simulated devices (default noise, one seed per take, no yaw).
Result<std::vector<EvalClip>> clips_from_bvh(const std::vector<std::string>& files, double rate_hz,
                                             std::uint64_t seed, std::vector<std::string>& skipped,
                                             VelocitySource velocity = VelocitySource::world);

}  // namespace sparsebody
