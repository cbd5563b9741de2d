#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "drivers/device_log/device_log_source.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody::cli {
namespace {

struct CalibrateOptions {
  std::string log;
  std::string out;
};

int run_calibrate(const CalibrateOptions& o) {
  auto source = create_device_log_source(o.log, Playback{});
  if (!source) return fail("calibrate", source.error());
  auto c = calibrate_offline(*source.value(), kModelRateHz);
  if (!c) return fail("calibrate", Error{o.log + ": " + c.error().message});
  const Status st = save_calibration(o.out, c.value());
  if (!st) return fail("calibrate", st.error());
  std::cout << "sparsebody calibrate: standing headset height " << c.value().headset_height_m
            << " m, controller span " << c.value().controller_span_m << " m ("
            << (c.value().span_measured ? std::to_string(c.value().tpose_ticks) + " T-pose ticks"
                                        : std::string("no T-pose seen: derived from height"))
            << ") -> " << o.out << "\n";
  return 0;
}

}  // namespace

void register_calibrate(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Measure height and arm span from a device log; save the scaled skeleton");
  cmd->add_option("--log", o->log, "Device log: stand upright, and hold a T-pose for a second")
      ->required();
  cmd->add_option("--out", o->out, "Calibration file to write (TOML)")->required();
  cmd->callback([o, &status] { status.code = run_calibrate(*o); });
}

}  // namespace sparsebody::cli
