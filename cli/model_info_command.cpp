#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "model/body_stream.hpp"
#include "model/model_catalog.hpp"

namespace sparsebody::cli {
namespace {

int run_model_info(const std::string& name_or_path) {
  const std::string path = model_path(name_or_path);
  auto model = BodyModel::load(path);
  if (!model) return fail("model-info", model.error());
  const ModelInfo& f = model.value()->info();
  // One tick through the network proves it runs, not just that it loads.
  BodyStream stream(model.value(), Skeleton::standard());
  BodyPose pose;
  FeatureFrame x{};
  stream.push(x, Vec3(0, 1.6, 0), true, pose);
  std::cout << path << ": " << to_string(f.kind) << " model, " << model.value()->parameters()
            << " parameters, " << f.rate_hz << " Hz, data " << f.data_hash << ", exported by "
            << (f.written_by.empty() ? "an unrecorded version" : "sparsebody " + f.written_by)
            << "; one tick ran, head at " << pose.world[index(Joint::head)].position.transpose()
            << "\n";
  return 0;
}

}  // namespace

void register_model_info(CLI::App& app, ExitStatus& status) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("model-info", "Load a weight file, check it, and run one tick");
  cmd->add_option("--model", *path, "A shipped model's name (sparsebody, lstm, avatarposer) or a weight file")->required();
  cmd->callback([path, &status] { status.code = run_model_info(*path); });
}

}  // namespace sparsebody::cli
