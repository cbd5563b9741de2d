#include "cli/replay_input.hpp"

#include "drivers/device_log/device_log_source.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody::cli {

namespace {

// The skeleton a log's body is drawn with: calibrated on the whole log first.
Result<Calibration> calibrate_on_log(const std::string& log, double rate_hz) {
  auto source = create_device_log_source(log, Playback{});
  if (!source) return source.error();
  auto c = calibrate_offline(*source.value(), rate_hz);
  if (!c) return Error{log + ": " + c.error().message};
  return c;
}

}  // namespace

Result<ReplayInput> open_replay_input(const std::string& bvh, const std::string& log,
                                      const BvhInputOptions& input, std::uint64_t seed,
                                      const Playback& playback) {
  if (bvh.empty() == log.empty()) return Error{"give exactly one of --bvh or --log"};
  ReplayInput in;
  if (!bvh.empty()) {
    auto load = input.to_load_options();
    if (!load) return load.error();
    auto motion = load_canonical_motion(bvh, load.value());
    if (!motion) return motion.error();
    SimulatorSettings sim = default_simulator_settings();
    sim.seed = seed;
    in.source = create_simulated_source(motion.value().motion, sim, playback, bvh);
    in.skeleton = motion.value().motion.skeleton;  // the subject's proportions
    in.skeleton_from = "the source skeleton";
    in.truth = std::move(motion.value().motion);
    return in;
  }
  auto source = create_device_log_source(log, playback);
  if (!source) return source.error();
  in.source = std::move(source.value());
  auto c = calibrate_on_log(log, kModelRateHz);
  if (!c) return c.error();
  in.skeleton = c.value().skeleton;
  in.skeleton_from = "calibration from the log";
  return in;
}

}  // namespace sparsebody::cli
