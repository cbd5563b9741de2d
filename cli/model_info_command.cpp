#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "model/body_estimator.hpp"

namespace sparsebody::cli {
namespace {

int run_model_info(const std::string& path) {
  auto est = BodyEstimator::load(path, Skeleton::standard());
  if (!est) return fail("model-info", est.error());
  const ModelFile& f = *est.value().file();
  // One tick through the network proves it runs, not just that it loads.
  BodyPose pose;
  FeatureFrame x{};
  est.value().push(x, Vec3(0, 1.6, 0), true, pose);
  std::size_t params = 0;
  for (const auto& [name, t] : f.weights.tensors())
    if (name.rfind("test.", 0) != 0) params += static_cast<std::size_t>(t.element_count());
  const char* kinds[] = {"sparsebody", "lstm", "avatarposer"};
  std::cout << path << ": " << kinds[static_cast<int>(f.kind)] << " model, " << params
            << " parameters, " << f.rate_hz << " Hz, data " << f.data_hash
            << "; one tick ran, head at " << pose.world[index(Joint::head)].position.transpose()
            << "\n";
  return 0;
}

}  // namespace

void register_model_info(CLI::App& app, ExitStatus& status) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("model-info", "Load a weight file, check it, and run one tick");
  cmd->add_option("--model", *path, "Weight file (safetensors)")->required();
  cmd->callback([path, &status] { status.code = run_model_info(*path); });
}

}  // namespace sparsebody::cli
