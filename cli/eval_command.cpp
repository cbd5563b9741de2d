#include <fmt/format.h>

#include <iostream>
#include <map>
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

// The clips to score, per velocity source of the features: a dataset file has one; BVH
// input is simulated once for each source the models ask for.
class ClipSource {
 public:
  explicit ClipSource(const EvalOptions& o) : o_(o) {
    dataset_ = o.data.size() > 12 && o.data.substr(o.data.size() - 12) == ".safetensors";
  }
  bool dataset() const { return dataset_; }
  Result<const std::vector<EvalClip>*> get(VelocitySource velocity) {
    if (auto it = cache_.find(velocity); it != cache_.end()) return &it->second;
    if (dataset_) {
      if (!cache_.empty()) return wrong_features(velocity);
      auto clips = clips_from_dataset(o_.data, o_.all);
      if (!clips) return clips.error();
      if (!clips.value().empty() && clips.value().front().velocity_source != velocity)
        return wrong_features(velocity);
      return &cache_.emplace(velocity, std::move(clips.value())).first->second;
    }
    auto files = find_bvh_files(o_.data);
    if (!files) return files.error();
    std::vector<std::string> skipped;
    auto clips = clips_from_bvh(files.value(), o_.rate, o_.seed, skipped, velocity);
    if (!clips) return clips.error();
    for (const auto& s : skipped) std::cerr << "sparsebody eval: warning: skipped " << s << "\n";
    return &cache_.emplace(velocity, std::move(clips.value())).first->second;
  }

 private:
  Error wrong_features(VelocitySource velocity) const {
    return Error{o_.data + ": its features do not have the velocities from " +
                 std::string(to_string(velocity)) +
                 " positions that the model was trained on; export a dataset with "
                 "'sparsebody dataset --velocity-from " +
                 std::string(to_string(velocity)) + "'"};
  }
  const EvalOptions& o_;
  bool dataset_ = false;
  std::map<VelocitySource, std::vector<EvalClip>> cache_;
};

int run_eval(const EvalOptions& o) {
  ClipSource source(o);
  const bool dataset = source.dataset();
  std::vector<EvalResult> results;
  for (const std::string& m : o.models) {
    auto est = load_estimator(m, Skeleton::standard());
    if (!est) return fail("eval", est.error());
    if (!dataset && est.value().file() && std::abs(est.value().file()->rate_hz - o.rate) > 1e-6)
      return fail("eval", Error{m + " runs at " + std::to_string(est.value().file()->rate_hz) +
                                " Hz; pass --rate to match"});
    auto clips = source.get(est.value().file() ? est.value().file()->velocity_source
                                               : VelocitySource::world);
    if (!clips) return fail("eval", clips.error());
    const std::vector<EvalClip>& clip_list = *clips.value();
    if (o.cadences.empty() || est.value().embedding_cadence() == 0) {
      results.push_back(evaluate(est.value(), m, clip_list, o.rate));
      continue;
    }
    for (const int k : o.cadences) {  // what each embedding cadence costs in accuracy
      est.value().set_embedding_cadence(k);
      results.push_back(
          evaluate(est.value(), fmt::format("{} (cadence {})", m, k), clip_list, o.rate));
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
  auto o = std::make_shared<EvalOptions>();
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
      ->check(CLI::Range(1, 1000))
      ->delimiter(',');
  cmd->add_flag("--json", o->json, "Print one JSON object keyed by model");
  cmd->add_flag("--all", o->all, "With a dataset file: every clip, not just validation");
  cmd->add_option("--seed", o->seed, "Simulator seed for BVH input")->capture_default_str();
  cmd->add_option("--rate", o->rate, "Tick rate for BVH input (the models' rate)")
      ->capture_default_str();
  cmd->callback([o, &status] { status.code = run_eval(*o); });
}

}  // namespace sparsebody::cli
