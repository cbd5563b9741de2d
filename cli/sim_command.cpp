#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

#include "cli/command.hpp"
#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"

namespace sparsebody::cli {
namespace {

struct SimOptions {
  std::string bvh;
  std::string out;
  BvhInputOptions input;
  std::uint64_t seed = 1;
  double head_hz = 90.0;
  double hand_hz = 60.0;
  double position_noise_mm = 1.0;
  double rotation_noise_deg = 0.5;
  double jitter_ms = 1.0;
  double dropout = 0.002;
  double dropout_length = 3.0;
  std::vector<double> clock_offset_ms = {0.0, 0.0, 0.0};
  bool no_noise = false;
};

int run_sim(const SimOptions& o) {
  auto load = o.input.to_load_options();
  if (!load) return fail("sim", load.error());
  auto loaded = load_canonical_motion(o.bvh, load.value());
  if (!loaded) return fail("sim", loaded.error());
  const Motion& motion = loaded.value().motion;

  SimulatorSettings settings = default_simulator_settings();
  settings.seed = o.seed;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    DeviceSimSettings& s = settings.devices[d];
    s.rate_hz = d == index(DeviceRole::head) ? o.head_hz : o.hand_hz;
    s.position_noise_m = o.no_noise ? 0.0 : o.position_noise_mm * 1e-3;
    s.rotation_noise_rad = o.no_noise ? 0.0 : o.rotation_noise_deg * std::numbers::pi / 180.0;
    s.jitter_ns = o.no_noise ? 0.0 : o.jitter_ms * 1e6;
    s.dropout_fraction = o.no_noise ? 0.0 : o.dropout;
    s.dropout_mean_samples = o.dropout_length;
    s.clock_offset_ns = o.clock_offset_ms[d] * 1e6;
  }
  const auto samples = simulate_devices(motion, settings);
  const Status written = write_device_log(o.out, samples);
  if (!written) return fail("sim", written.error());

  std::array<std::size_t, kDeviceCount> counts{};
  for (const auto& s : samples) ++counts[index(s.device)];
  const RetargetReport& r = loaded.value().report;
  std::cout << "sparsebody sim: " << o.bvh << " (" << r.scheme << " skeleton, " << unit_name(r.unit)
            << ", " << motion.frames.size() << " frames at " << motion.frame_rate << " fps, "
            << motion.duration_seconds() << " s) -> " << o.out << ": " << counts[0] << " head, "
            << counts[1] << " left_hand, " << counts[2] << " right_hand samples\n";
  return 0;
}

}  // namespace

void register_sim(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sim", "Simulate a headset and two controllers from a BVH motion; write a device log");
  cmd->add_option("--bvh", o->bvh, "Input BVH file")->required();
  cmd->add_option("--out", o->out, "Output device log (CSV: t_ns,device,px,py,pz,qw,qx,qy,qz)")
      ->required();
  o->input.add_to(*cmd);
  cmd->add_option("--seed", o->seed, "Random seed (same seed, same log)")->capture_default_str();
  cmd->add_option("--head-hz", o->head_hz, "Headset rate")
      ->check(finite_range(1.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--hand-hz", o->hand_hz, "Controller rate")
      ->check(finite_range(1.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--position-noise-mm", o->position_noise_mm, "Position noise, std dev per axis")
      ->check(finite_range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--rotation-noise-deg", o->rotation_noise_deg,
                  "Rotation noise, std dev per axis of the rotation vector")
      ->check(finite_range(0.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--jitter-ms", o->jitter_ms,
                  "Timestamp jitter, std dev (clipped to 0.45 of a period)")
      ->check(finite_range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--dropout", o->dropout, "Fraction of samples lost in dropouts")
      ->check(finite_range(0.0, 0.99))
      ->capture_default_str();
  cmd->add_option("--dropout-length", o->dropout_length, "Mean dropout burst, in samples")
      ->check(finite_range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--clock-offset-ms", o->clock_offset_ms,
                  "Clock offset of head, left_hand and right_hand (three values)")
      ->expected(3)
      ->check(finite_range(-1e9, 1e9))  // far from the int64 nanosecond limits
      ->capture_default_str();
  cmd->add_flag("--no-noise", o->no_noise,
                "Exact poses and timestamps: no noise, jitter or dropouts");
  cmd->callback([o, &status] { status.code = run_sim(*o); });
}

}  // namespace sparsebody::cli
