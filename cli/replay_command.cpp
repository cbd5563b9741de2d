#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/model_path.hpp"
#include "drivers/device_log/device_log_source.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "mocap/bvh_writer.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody::cli {
namespace {

struct ReplayOptions {
  std::string bvh;
  std::string log;
  std::string model = "sparsebody";
  std::string out_bvh;
  std::string out_units = "cm";
  std::uint64_t seed = 1;
  BvhInputOptions input;
};

// The skeleton a log's body is drawn with: calibrated on the whole log first.
Result<Calibration> calibrate_on_log(const std::string& log, double rate_hz) {
  auto source = create_device_log_source(log, Playback{});
  if (!source) return source.error();
  auto c = calibrate_offline(*source.value(), rate_hz);
  if (!c) return Error{log + ": " + c.error().message};
  return c;
}

int run_replay(const ReplayOptions& o) {
  if (o.bvh.empty() == o.log.empty()) return fail("replay", Error{"give exactly one of --bvh or --log"});
  const auto unit = parse_unit_option("--out-units", o.out_units);
  if (!unit) return fail("replay", unit.error());
  auto model = load_model(o.model);
  if (!model) return fail("replay", model.error());
  const double rate = model.value()->info().rate_hz;

  std::unique_ptr<DeviceSource> source;
  TrackerOptions options;
  std::string skeleton_from;
  if (!o.bvh.empty()) {
    auto load = o.input.to_load_options();
    if (!load) return fail("replay", load.error());
    auto motion = load_canonical_motion(o.bvh, load.value());
    if (!motion) return fail("replay", motion.error());
    SimulatorSettings sim = default_simulator_settings();
    sim.seed = o.seed;
    source = create_simulated_source(motion.value().motion, sim, Playback{}, o.bvh);
    options.skeleton = motion.value().motion.skeleton;  // the subject's proportions
    skeleton_from = "the source skeleton";
  } else {
    auto log = create_device_log_source(o.log, Playback{});
    if (!log) return fail("replay", log.error());
    source = std::move(log.value());
    auto c = calibrate_on_log(o.log, rate);
    if (!c) return fail("replay", c.error());
    options.skeleton = c.value().skeleton;
    skeleton_from = "calibration from the log";
  }
  auto tracker = BodyTracker::create(model.value(), options);
  if (!tracker) return fail("replay", tracker.error());

  Motion out;
  out.skeleton = options.skeleton;
  out.frame_rate = rate;
  std::size_t invalid = 0;
  const auto replayed = replay_offline(tracker.value(), *source, [&](const TrackerTick& tick) {
    invalid += !tick.body.valid;
    MotionFrame f;
    f.root_position = tick.body.world[0].position;
    f.local_rotations = tick.body.local_rotations;
    out.frames.push_back(f);
  });
  if (!replayed) return fail("replay", replayed.error());
  if (out.frames.empty()) return fail("replay", Error{"no tick is covered by all three devices"});
  const Status st = write_bvh_file(o.out_bvh, out, unit.value());
  if (!st) return fail("replay", st.error());
  std::cout << "sparsebody replay: " << (o.bvh.empty() ? o.log : o.bvh) << " -> " << o.out_bvh << ": "
            << out.frames.size() << " frames at " << rate << " fps by " << o.model << ", skeleton from "
            << skeleton_from << (invalid ? ", " + std::to_string(invalid) + " ticks with a lost device" : "") << "\n";
  return 0;
}

}  // namespace

void register_replay(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Run a BVH (through simulated devices) or a device log through the model; write the body as BVH");
  cmd->add_option("--bvh", o->bvh, "Source motion: simulated devices with default noise");
  cmd->add_option("--log", o->log, "Device log (CSV); the skeleton comes from calibrating on it");
  cmd->add_option("--model", o->model, "Model name or weight file")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Simulator seed (with --bvh)")->capture_default_str();
  cmd->add_option("--out-bvh", o->out_bvh, "Estimated body (canonical skeleton, input's world frame)")->required();
  cmd->add_option("--out-units", o->out_units, "Length unit of the output BVH")->capture_default_str();
  o->input.add_to(*cmd);
  cmd->callback([o, &status] { status.code = run_replay(*o); });
}

}  // namespace sparsebody::cli
