#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/model_path.hpp"
#include "dataset/take_simulation.hpp"
#include "pipeline/calibration.hpp"
#include "sim/bvh_writer.hpp"
#include "sim/device_log.hpp"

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

int run_replay(const ReplayOptions& o) {
  if (o.bvh.empty() == o.log.empty()) return fail("replay", Error{"give exactly one of --bvh or --log"});
  const auto unit = parse_unit_option("--out-units", o.out_units);
  if (!unit) return fail("replay", unit.error());
  auto est = load_estimator(o.model, Skeleton::standard());
  if (!est) return fail("replay", est.error());
  const double rate = est.value().file() ? est.value().file()->rate_hz : 30.0;
  // The features the model was trained on (an ablation model may want normalised velocities).
  const VelocitySource velocity =
      est.value().file() ? est.value().file()->velocity_source : VelocitySource::world;
  AlignerConfig align;
  align.rate_hz = rate;

  std::vector<AlignedFrame> frames;
  std::vector<FeatureFrame> features;
  Skeleton skeleton;
  std::string source;
  if (!o.bvh.empty()) {
    auto load = o.input.to_load_options();
    if (!load) return fail("replay", load.error());
    auto motion = load_canonical_motion(o.bvh, load.value());
    if (!motion) return fail("replay", motion.error());
    SimulatorSettings sim = default_simulator_settings();
    sim.seed = o.seed;
    SimulatedTake take = simulate_take(motion.value().motion, sim, align, velocity);
    frames = std::move(take.frames);
    features = std::move(take.features);
    skeleton = motion.value().motion.skeleton;  // the subject's proportions
    source = "the source skeleton";
  } else {
    auto samples = read_device_log(o.log);
    if (!samples) return fail("replay", samples.error());
    OfflineAlignment a = align_offline(samples.value(), align);
    frames = std::move(a.frames);
    features = compute_features(frames, velocity);
    CalibrationEstimator cal;
    for (const auto& f : frames) cal.add(f);
    auto c = cal.result();
    if (!c) return fail("replay", Error{o.log + ": " + c.error().message});
    skeleton = c.value().skeleton;
    source = "calibration from the log";
  }
  if (frames.empty()) return fail("replay", Error{"no tick is covered by all three devices"});

  est.value().set_skeleton(skeleton);
  est.value().reset();
  Motion out;
  out.skeleton = skeleton;
  out.frame_rate = rate;
  BodyPose pose;
  std::size_t invalid = 0;
  for (std::size_t t = 0; t < frames.size(); ++t) {
    est.value().push(features[t], frames[t].poses[index(DeviceRole::head)].position, frames[t].valid(), pose);
    invalid += !pose.valid;
    MotionFrame f;
    f.root_position = pose.world[0].position;
    f.local_rotations = pose.local_rotations;
    out.frames.push_back(f);
  }
  const Status st = write_bvh_file(o.out_bvh, out, unit.value());
  if (!st) return fail("replay", st.error());
  std::cout << "sparsebody replay: " << (o.bvh.empty() ? o.log : o.bvh) << " -> " << o.out_bvh << ": "
            << out.frames.size() << " frames at " << rate << " fps by " << o.model << ", skeleton from "
            << source << (invalid ? ", " + std::to_string(invalid) + " ticks with a lost device" : "") << "\n";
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
