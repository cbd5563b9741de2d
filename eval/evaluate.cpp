#include "eval/evaluate.hpp"

namespace sparsebody {

EvalResult evaluate(BodyEstimator& estimator, const std::string& name,
                    const std::vector<EvalClip>& clips, double rate_hz) {
  EvalResult r;
  r.model = name;
  MetricsAccumulator all(rate_hz);
  std::map<std::string, MetricsAccumulator> by_motion;
  BodyPose pose;
  for (const EvalClip& c : clips) {
    estimator.reset();
    estimator.set_skeleton(c.skeleton);
    all.begin_clip();
    auto& mine = by_motion.try_emplace(c.motion, rate_hz).first->second;
    mine.begin_clip();
    for (std::size_t t = 0; t < c.features.size(); ++t) {
      estimator.push(c.features[t], c.head_device[t], true, pose);
      all.add(pose, c.truth_rotations[t], c.truth_world[t], c.skeleton);
      mine.add(pose, c.truth_rotations[t], c.truth_world[t], c.skeleton);
    }
  }
  r.overall = all.result();
  for (const auto& [motion, acc] : by_motion) r.per_motion[motion] = acc.result();
  return r;
}

}  // namespace sparsebody
