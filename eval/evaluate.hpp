// Runs one model causally over every clip or take (each tick predicted from its past only)
// and scores it, overall and per motion. Dataset clips enter at the model's stage (their
// features were computed by the tracker at export); mocap takes go through the whole
// tracker, from simulated device samples on.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "eval/eval_clip.hpp"
#include "eval/metrics.hpp"

namespace sparsebody {

struct EvalResult {
  std::string model;
  Metrics overall;
  std::map<std::string, Metrics> per_motion;
  std::vector<std::string> skipped;  // "take: reason" for takes that gave no tick
};

struct EvalOptions {
  std::string name;           // the result's label
  int embedding_cadence = 0;  // 0: the model's
};

EvalResult evaluate(const std::shared_ptr<const BodyModel>& model, const EvalOptions& options,
                    const std::vector<EvalClip>& clips);

// An Error when the model cannot run on the takes (a rate out of range).
Result<EvalResult> evaluate(const std::shared_ptr<const BodyModel>& model,
                            const EvalOptions& options, const std::vector<EvalTake>& takes);

}  // namespace sparsebody
