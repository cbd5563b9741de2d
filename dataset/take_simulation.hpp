// One take through the devices and the pipeline: simulated headset and controllers, the
// offline alignment, the 54 features per tick, and the ground-truth body at every tick.
// Shared by the dataset export and the evaluation, so both see exactly the same inputs.
#pragma once

#include <vector>

#include "core/forward_kinematics.hpp"
#include "pipeline/offline.hpp"
#include "sim/device_simulator.hpp"

namespace sparsebody {

struct SimulatedTake {
  std::vector<AlignedFrame> frames;
  std::vector<FeatureFrame> features;
  std::vector<MotionFrame> truth;       // canonical pose at each tick
  std::vector<JointPoses> truth_world;  // its world joint poses
  InputStats stats;
};

SimulatedTake simulate_take(const Motion& motion, const SimulatorSettings& sim,
                            const AlignerConfig& align,
                            VelocitySource velocity = VelocitySource::world);

}  // namespace sparsebody
