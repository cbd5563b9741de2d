#include <fmt/format.h>

#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "model/model_catalog.hpp"
#include "dataset/dataset_export.hpp"
#include "eval/evaluate.hpp"

namespace sparsebody::cli {
namespace {

struct EvalCommandOptions {
  std::string data;
  std::vector<std::string> models = {"sparsebody", "lstm", "avatarposer", "ik"};
  bool json = false;
  bool all = false;
  std::uint64_t seed = 1;
  double rate = kModelRateHz;
  std::vector<int> cadences;  // empty: each file's me_cadence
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

// The clips to score: a dataset file's (features of one velocity source, checked against
// each model's), or BVH takes, whose simulated devices go through each model's tracker.
class EvalInput {
 public:
  explicit EvalInput(const EvalCommandOptions& o) : o_(o) {
    dataset_ = o.data.size() > 12 && o.data.substr(o.data.size() - 12) == ".safetensors";
  }
  bool dataset() const { return dataset_; }
  Status load() {
    if (dataset_) {
      auto clips = clips_from_dataset(o_.data, o_.all);
      if (!clips) return clips.error();
      clips_ = std::move(clips.value());
      return Ok{};
    }
    auto files = find_bvh_files(o_.data);
    if (!files) return files.error();
    std::vector<std::string> skipped;
    auto takes = takes_from_bvh(files.value(), o_.seed, skipped);
    if (!takes) return takes.error();
    for (const auto& s : skipped) std::cerr << "sparsebody eval: warning: skipped " << s << "\n";
    takes_ = std::move(takes.value());
    return Ok{};
  }
  Result<EvalResult> evaluate(const std::shared_ptr<const BodyModel>& model,
                              const EvalOptions& options) {
    if (!dataset_) {
      auto r = sparsebody::evaluate(model, options, takes_);
      if (r && !warned_)
        for (const auto& s : r.value().skipped)
          std::cerr << "sparsebody eval: warning: skipped " << s << "\n";
      warned_ = true;
      return r;
    }
    const VelocitySource velocity = model->info().velocity_source;
    if (!clips_.empty() && clips_.front().velocity_source != velocity)
      return Error{o_.data + ": its features do not have the velocities from " +
                   std::string(to_string(velocity)) +
                   " positions that the model was trained on; export a dataset with "
                   "'sparsebody dataset --velocity-from " +
                   std::string(to_string(velocity)) + "'"};
    return sparsebody::evaluate(model, options, clips_);
  }

 private:
  const EvalCommandOptions& o_;
  bool dataset_ = false, warned_ = false;
  std::vector<EvalClip> clips_;
  std::vector<EvalTake> takes_;
};

int run_eval(const EvalCommandOptions& o) {
  EvalInput input(o);
  if (const Status st = input.load(); !st) return fail("eval", st.error());
  std::vector<EvalResult> results;
  for (const std::string& m : o.models) {
    auto model = load_model(m);
    if (!model) return fail("eval", model.error());
    const double rate = model.value()->info().rate_hz;
    if (!input.dataset() && std::abs(rate - o.rate) > 1e-6)
      return fail("eval", Error{m + " runs at " + std::to_string(rate) +
                                " Hz; pass --rate to match"});
    std::vector<EvalOptions> runs;
    if (o.cadences.empty() || model.value()->info().kind != ModelKind::sparsebody)
      runs.push_back({m, 0});
    else  // what each embedding cadence costs in accuracy
      for (const int k : o.cadences) runs.push_back({fmt::format("{} (cadence {})", m, k), k});
    for (const EvalOptions& run : runs) {
      auto r = input.evaluate(model.value(), run);
      if (!r) return fail("eval", r.error());
      results.push_back(std::move(r.value()));
    }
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
  auto o = std::make_shared<EvalCommandOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Score models on a BVH folder or an exported dataset");
  cmd->add_option(
         "--data", o->data,
         "BVH file or folder (simulated devices), or a dataset .safetensors (its validation clips)")
      ->required();
  cmd->add_option("--model", o->models,
                  "Model names (sparsebody, lstm, avatarposer, ik) or weight files")
      ->capture_default_str();
  cmd->add_option("--cadence", o->cadences,
                  "Embedding cadences (ticks) to score models with a motion embedding at; one "
                  "row each, named 'MODEL (cadence N)'. Default: the file's")
      ->check(finite_range(1, 1000))
      ->delimiter(',');
  cmd->add_flag("--json", o->json, "Print one JSON object keyed by model");
  cmd->add_flag("--all", o->all, "With a dataset file: every clip, not just validation");
  cmd->add_option("--seed", o->seed, "Simulator seed for BVH input")->capture_default_str();
  cmd->add_option("--rate", o->rate, "Tick rate for BVH input (the models' rate)")
      ->check(finite_range(1.0, 240.0))
      ->capture_default_str();
  cmd->callback([o, &status] { status.code = run_eval(*o); });
}

}  // namespace sparsebody::cli
