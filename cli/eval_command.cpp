#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/model_path.hpp"
#include "dataset/dataset_export.hpp"
#include "eval/evaluate.hpp"

namespace sparsebody::cli {
namespace {

struct EvalOptions {
  std::string data;
  std::vector<std::string> models = {"sparsebody", "lstm", "avatarposer", "ik"};
  bool json = false;
  bool all = false;
  std::uint64_t seed = 1;
  double rate = 30.0;
};

nlohmann::json to_json(const Metrics& m) {
  return {{"clips", m.clips},
          {"frames", m.frames},
          {"mpjpe_cm", m.mpjpe_cm},
          {"global_mpjpe_cm", m.global_mpjpe_cm},
          {"legs_mpjpe_cm", m.legs_mpjpe_cm},
          {"hand_pe_cm", m.hand_pe_cm},
          {"mpjve_cms", m.mpjve_cms},
          {"jitter", m.jitter},
          {"mpjre_deg", m.mpjre_deg}};
}

std::string row(const std::string& name, const Metrics& m) {
  return fmt::format(
      "{:<26} {:>6} {:>8} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f}\n", name,
      m.clips, m.frames, m.mpjpe_cm, m.global_mpjpe_cm, m.legs_mpjpe_cm, m.hand_pe_cm, m.mpjve_cms,
      m.jitter, m.mpjre_deg);
}

int run_eval(const EvalOptions& o) {
  std::vector<std::string> skipped;
  Result<std::vector<EvalClip>> clips = Error{""};
  const bool dataset = o.data.size() > 12 && o.data.substr(o.data.size() - 12) == ".safetensors";
  if (dataset) {
    clips = clips_from_dataset(o.data, o.all);
  } else {
    auto files = find_bvh_files(o.data);
    if (!files) return fail("eval", files.error());
    clips = clips_from_bvh(files.value(), o.rate, o.seed, skipped);
  }
  if (!clips) return fail("eval", clips.error());
  for (const auto& s : skipped) std::cerr << "sparsebody eval: warning: skipped " << s << "\n";
  std::vector<EvalResult> results;
  for (const std::string& m : o.models) {
    auto est = load_estimator(m, Skeleton::standard());
    if (!est) return fail("eval", est.error());
    if (!dataset && est.value().file() && std::abs(est.value().file()->rate_hz - o.rate) > 1e-6)
      return fail("eval", Error{m + " runs at " + std::to_string(est.value().file()->rate_hz) +
                                " Hz; pass --rate to match"});
    results.push_back(evaluate(est.value(), m, clips.value(), o.rate));
  }
  if (o.json) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& r : results) {
      out[r.model] = to_json(r.overall);
      for (const auto& [motion, m] : r.per_motion) out[r.model]["per_motion"][motion] = to_json(m);
    }
    std::cout << out.dump(1) << "\n";
    return 0;
  }
  const std::string header = fmt::format(
      "{:<26} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "model", "clips", "frames",
      "MPJPE", "global", "legs", "hands", "MPJVE", "jitter", "MPJRE");
  std::cout << "units: cm (MPJPE, global, legs, hands), cm/s (MPJVE), 10^2 m/s^3 (jitter), degrees "
               "(MPJRE)\n"
            << header;
  for (const auto& r : results) std::cout << row(r.model, r.overall);
  for (const auto& r : results) {
    std::cout << "\n" << r.model << " per motion\n" << header;
    for (const auto& [motion, m] : r.per_motion) std::cout << row("  " + motion, m);
  }
  return 0;
}

}  // namespace

void register_eval(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Score models on a BVH folder or an exported dataset");
  cmd->add_option(
         "--data", o->data,
         "BVH file or folder (simulated devices), or a dataset .safetensors (its validation clips)")
      ->required();
  cmd->add_option("--model", o->models,
                  "Model names (sparsebody, lstm, avatarposer, ik) or weight files")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object keyed by model");
  cmd->add_flag("--all", o->all, "With a dataset file: every clip, not just validation");
  cmd->add_option("--seed", o->seed, "Simulator seed for BVH input")->capture_default_str();
  cmd->add_option("--rate", o->rate, "Tick rate for BVH input (the models' rate)")
      ->capture_default_str();
  cmd->callback([o, &status] { status.code = run_eval(*o); });
}

}  // namespace sparsebody::cli
