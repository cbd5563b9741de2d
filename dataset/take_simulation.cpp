#include "dataset/take_simulation.hpp"

#include "sim/resample.hpp"

namespace sparsebody {

SimulatedTake simulate_take(const Motion& motion, const SimulatorSettings& sim,
                            const AlignerConfig& align, VelocitySource velocity) {
  SimulatedTake take;
  OfflineAlignment aligned = align_offline(simulate_devices(motion, sim), align);
  take.frames = std::move(aligned.frames);
  take.stats = aligned.stats;
  take.features = compute_features(take.frames, velocity);
  take.truth.reserve(take.frames.size());
  take.truth_world.reserve(take.frames.size());
  for (const AlignedFrame& f : take.frames) {
    // Simulated timestamps are motion time (plus jitter and any clock offset).
    take.truth.push_back(sample_motion(motion, ns_to_seconds(f.t_ns)));
    take.truth_world.push_back(forward_kinematics(motion.skeleton, take.truth.back()));
  }
  return take;
}

}  // namespace sparsebody
