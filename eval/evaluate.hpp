// Runs one estimator causally over every clip (each tick predicted from its past only)
// and scores it, overall and per motion.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "eval/eval_clip.hpp"
#include "eval/metrics.hpp"

namespace sparsebody {

struct EvalResult {
  std::string model;
  Metrics overall;
  std::map<std::string, Metrics> per_motion;
};

EvalResult evaluate(BodyEstimator& estimator, const std::string& name,
                    const std::vector<EvalClip>& clips, double rate_hz);

}  // namespace sparsebody
