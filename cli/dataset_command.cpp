#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "dataset/dataset_export.hpp"

namespace sparsebody::cli {
namespace {

struct DatasetCliOptions {
  std::string bvh;
  std::string out;
  DatasetOptions options;
  bool no_yaw = false;
  std::string velocity_from = "world";
};

int run_dataset(const DatasetCliOptions& o) {
  auto files = find_bvh_files(o.bvh);
  if (!files) return fail("dataset", files.error());
  DatasetOptions options = o.options;
  options.random_yaw = !o.no_yaw;
  const auto velocity = parse_velocity_source(o.velocity_from);
  if (!velocity)
    return fail("dataset", Error{"--velocity-from '" + o.velocity_from +
                                 "' is not one of world, normalised"});
  options.velocity = *velocity;
  auto summary = export_dataset(files.value(), o.out, options);
  if (!summary) return fail("dataset", summary.error());
  const DatasetSummary& s = summary.value();
  for (const auto& why : s.skipped)
    std::cerr << "sparsebody dataset: warning: skipped " << why << "\n";
  std::cout << "sparsebody dataset: " << s.takes << " takes (" << s.train_takes << " train, "
            << s.validation_takes << " validation), " << s.frames << " ticks at " << options.rate_hz
            << " Hz x " << options.augmentations << " augmentations -> " << o.out
            << (s.skipped.empty() ? "" : "; " + std::to_string(s.skipped.size()) + " skipped")
            << "\n";
  return 0;
}

}  // namespace

void register_dataset(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<DatasetCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "dataset",
      "Export training data: canonical motion plus pipeline features of simulated devices");
  cmd->add_option("--bvh", o->bvh, "A BVH file or a folder searched recursively")->required();
  cmd->add_option("--out", o->out, "Output safetensors file")->required();
  cmd->add_option("--rate", o->options.rate_hz, "Model tick rate")
      ->check(finite_range(1.0, 240.0))
      ->capture_default_str();
  cmd->add_option("--augmentations", o->options.augmentations,
                  "Simulated-device runs per take, each with its own noise and yaw")
      ->check(finite_range(1, 64))
      ->capture_default_str();
  cmd->add_option("--validation-fraction", o->options.validation_fraction,
                  "Share of takes held out for validation (by a hash of the take name)")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--seed", o->options.seed, "Seed for noise and yaw")->capture_default_str();
  cmd->add_flag("--no-yaw", o->no_yaw, "Keep each take's own heading");
  cmd->add_option("--velocity-from", o->velocity_from,
                  "Positions the velocity features come from: world (the runtime's) or "
                  "normalised (the model card's ablation)")
      ->capture_default_str();
  cmd->callback([o, &status] { status.code = run_dataset(*o); });
}

}  // namespace sparsebody::cli
