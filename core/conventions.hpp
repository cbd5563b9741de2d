// The sizes and rates that every stage and the training code share, in one place. The
// Python side reads these lines (training/sparsebody_train/conventions.py parses this
// file), so keep each as `inline constexpr <type> <name> = <number>;` on one line.
#pragma once

#include <cstddef>

namespace sparsebody {

// The canonical skeleton's joints (SMPL order, core/skeleton.hpp).
inline constexpr std::size_t kJointCount = 22;
// Values in a 6D rotation (the first two columns of the rotation matrix).
inline constexpr std::size_t kRot6dValues = 6;
// A network's output: the root's global orientation and 21 local rotations, 6D each.
inline constexpr std::size_t kPoseValues = 132;
// Sparse motion features per tick (pipeline/features.hpp): 3 devices x (3 + 3 + 6 + 6).
inline constexpr std::size_t kFeatureCount = 54;
// Ticks of the causal feature window the sparse encoder reads.
inline constexpr std::size_t kWindowTicks = 60;
// The tick rate the shipped models are trained at and the pipeline defaults to (a weight
// file records its own; a tracker runs at its model's).
inline constexpr double kModelRateHz = 30.0;

static_assert(kPoseValues == kJointCount * kRot6dValues);

}  // namespace sparsebody
