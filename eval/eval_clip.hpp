// What the evaluation scores a model on. Two kinds of input:
//   EvalClip: a dataset's clip (written by `sparsebody dataset`): its features, headset
//             positions and ground truth per tick, as the tracker computed them at export;
//   EvalTake: a mocap take, whose simulated devices go through the whole tracker (samples
//             in, aligned ticks, features, body) for every model scored.
#pragma once

#include <string>
#include <vector>

#include "core/forward_kinematics.hpp"
#include "core/result.hpp"
#include "drivers/simulated/device_simulator.hpp"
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

struct EvalTake {
  std::string name;
  std::string motion;  // label for the per-motion breakdown
  Motion truth;        // canonical motion, the subject's skeleton
  SimulatorSettings devices;
};

// "dataset-2_walk-turn-left_normal_012" -> "walk-turn-left"; other names lose a trailing
// "_<digits>" take number.
std::string motion_label(const std::string& stem);

// The validation clips (or all, with `all`) of a file written by `sparsebody dataset`.
Result<std::vector<EvalClip>> clips_from_dataset(const std::string& path, bool all);

// BVH takes with simulated devices (default noise, one seed per take, no yaw). Files that
// cannot be loaded are listed in `skipped`.
Result<std::vector<EvalTake>> takes_from_bvh(const std::vector<std::string>& files,
                                             std::uint64_t seed,
                                             std::vector<std::string>& skipped);

}  // namespace sparsebody
