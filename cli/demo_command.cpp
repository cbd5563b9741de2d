#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "mocap/bvh_writer.hpp"
#include "mocap/demo_motion.hpp"
#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"

namespace sparsebody::cli {
namespace {

struct DemoOptions {
  std::string out_dir = "sparsebody-demo";
  double seconds = 10.0;
  std::uint64_t seed = 1;
};

int run_demo(const DemoOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) return fail("demo", Error{o.out_dir + ": cannot create directory: " + ec.message()});
  const std::string bvh = o.out_dir + "/walk_and_reach.bvh";
  const std::string log = o.out_dir + "/walk_and_reach_devices.csv";

  // The demo goes through the same files and parsers a user's data does.
  const Status wrote_bvh = write_bvh_file(bvh, make_demo_motion(o.seconds, 60.0));
  if (!wrote_bvh) return fail("demo", wrote_bvh.error());
  auto loaded = load_canonical_motion(bvh);
  if (!loaded) return fail("demo", loaded.error());
  SimulatorSettings settings = default_simulator_settings();
  settings.seed = o.seed;
  const auto samples = simulate_devices(loaded.value().motion, settings);
  const Status wrote_log = write_device_log(log, samples);
  if (!wrote_log) return fail("demo", wrote_log.error());
  auto reread = read_device_log(log);
  if (!reread) return fail("demo", reread.error());

  std::cout << "sparsebody demo: procedural walk-and-reach, " << o.seconds << " s\n"
            << "  motion:  " << bvh << " (" << loaded.value().motion.frames.size() << " frames, "
            << loaded.value().report.scheme << " skeleton)\n"
            << "  devices: " << log << " (" << reread.value().size() << " samples)\n";
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    std::size_t n = 0;
    TimeNs first = 0;
    TimeNs last = 0;
    for (const auto& s : reread.value()) {
      if (index(s.device) != d) continue;
      if (n++ == 0) first = s.t_ns;
      last = s.t_ns;
    }
    const double rate = n > 1 ? static_cast<double>(n - 1) / ns_to_seconds(last - first) : 0.0;
    std::cout << "    " << kDeviceNames[d] << ": " << n << " samples, " << rate
              << " Hz measured (set " << settings.devices[d].rate_hz << " Hz)\n";
  }
  return 0;
}

}  // namespace

void register_demo(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Generate a procedural walk-and-reach BVH and simulate the devices for it");
  cmd->add_option("--out-dir", o->out_dir, "Where the demo files go")->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "Length of the motion")
      ->check(finite_range(1.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Simulator seed")->capture_default_str();
  cmd->callback([o, &status] { status.code = run_demo(*o); });
}

}  // namespace sparsebody::cli
