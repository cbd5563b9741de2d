#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "mocap/bvh_writer.hpp"

namespace sparsebody::cli {
namespace {

struct ConvertOptions {
  std::string bvh;
  std::string out;
  BvhInputOptions input;
  double rate = 0.0;
  std::string out_units = "cm";
};

int run_convert(const ConvertOptions& o) {
  auto load = o.input.to_load_options();
  if (!load) return fail("convert", load.error());
  const auto out_unit = parse_unit_option("--out-units", o.out_units);
  if (!out_unit) return fail("convert", out_unit.error());
  if (o.rate > 0.0) load.value().rate_hz = o.rate;
  auto loaded = load_canonical_motion(o.bvh, load.value());
  if (!loaded) return fail("convert", loaded.error());
  const Status written = write_bvh_file(o.out, loaded.value().motion, out_unit.value());
  if (!written) return fail("convert", written.error());
  const RetargetReport& r = loaded.value().report;
  std::cout << "sparsebody convert: " << o.bvh << " (" << r.scheme << " skeleton, "
            << unit_name(r.unit) << ") -> " << o.out << ": " << loaded.value().motion.frames.size()
            << " frames at " << loaded.value().motion.frame_rate
            << " fps; head/wrist retarget error " << r.max_effector_error_m * 1000.0 << " mm\n";
  return 0;
}

}  // namespace

void register_convert(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Retarget a BVH onto the canonical 22-joint skeleton and write it as BVH");
  cmd->add_option("--bvh", o->bvh, "Input BVH file")->required();
  cmd->add_option("--out", o->out, "Output BVH file")->required();
  o->input.add_to(*cmd);
  cmd->add_option("--rate", o->rate, "Resample to this frame rate (default: keep the input's)")
      ->check(finite_range(1.0, 1000.0));
  cmd->add_option("--out-units", o->out_units, "Length unit of the output: m, cm, mm, in")
      ->capture_default_str();
  cmd->callback([o, &status] { status.code = run_convert(*o); });
}

}  // namespace sparsebody::cli
