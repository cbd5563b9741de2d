// Each subcommand registers itself on the app; its callback stores the exit status.
#pragma once

#include <CLI/CLI.hpp>
#include <string_view>

#include "core/result.hpp"
#include "mocap/length_units.hpp"
#include "mocap/motion_loader.hpp"

namespace sparsebody::cli {

struct ExitStatus {
  int code = 0;
};

void register_sim(CLI::App& app, ExitStatus& status);
void register_convert(CLI::App& app, ExitStatus& status);
void register_demo(CLI::App& app, ExitStatus& status);
void register_skeletons(CLI::App& app, ExitStatus& status);
void register_features(CLI::App& app, ExitStatus& status);
void register_calibrate(CLI::App& app, ExitStatus& status);
void register_dataset(CLI::App& app, ExitStatus& status);
void register_model_info(CLI::App& app, ExitStatus& status);
void register_eval(CLI::App& app, ExitStatus& status);
void register_bench(CLI::App& app, ExitStatus& status);
void register_replay(CLI::App& app, ExitStatus& status);
void register_status(CLI::App& app, ExitStatus& status);
void register_decode(CLI::App& app, ExitStatus& status);
void register_record(CLI::App& app, ExitStatus& status);
void register_devices(CLI::App& app, ExitStatus& status);
void register_view(CLI::App& app, ExitStatus& status);

// A number option's check: the whole text is a number, finite, in [lo, hi]. CLI11's Range
// lets NaN through (every comparison with it is false), which then hangs or poisons a run.
CLI::Validator finite_range(double lo, double hi);

// Prints "sparsebody <command>: error: <message>" to stderr and returns 1.
int fail(std::string_view command, const Error& error);

// The unit an option names (m, cm, mm, in, cmu), or an Error naming the option.
Result<LengthUnit> parse_unit_option(std::string_view option, const std::string& value);

// --units / --scheme, shared by every command that reads BVH.
struct BvhInputOptions {
  std::string units;
  std::string scheme;
  void add_to(CLI::App& cmd);
  Result<MotionLoadOptions> to_load_options() const;
};

}  // namespace sparsebody::cli
