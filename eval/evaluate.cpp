#include "eval/evaluate.hpp"

#include "drivers/simulated/simulated_source.hpp"
#include "mocap/resample.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody {
namespace {

// Every tick scored twice: into the overall figures and into its motion's.
class Scores {
 public:
  explicit Scores(double rate_hz) : rate_(rate_hz), all_(rate_hz) {}
  void begin_clip(const std::string& motion) {
    all_.begin_clip();
    mine_ = &by_motion_.try_emplace(motion, rate_).first->second;
    mine_->begin_clip();
  }
  void add(const BodyPose& pose, const std::array<Quat, kJointCount>& truth_rotations,
           const JointPoses& truth_world, const Skeleton& skeleton) {
    all_.add(pose, truth_rotations, truth_world, skeleton);
    mine_->add(pose, truth_rotations, truth_world, skeleton);
  }
  void into(EvalResult& r) const {
    r.overall = all_.result();
    for (const auto& [motion, acc] : by_motion_) r.per_motion[motion] = acc.result();
  }

 private:
  double rate_;
  MetricsAccumulator all_;
  std::map<std::string, MetricsAccumulator> by_motion_;
  MetricsAccumulator* mine_ = nullptr;
};

}  // namespace

EvalResult evaluate(const std::shared_ptr<const BodyModel>& model, const EvalOptions& options,
                    const std::vector<EvalClip>& clips) {
  EvalResult r;
  r.model = options.name;
  Scores scores(model->info().rate_hz);
  BodyStream stream(model, Skeleton::standard());
  stream.set_embedding_cadence(options.embedding_cadence);
  BodyPose pose;
  for (const EvalClip& c : clips) {
    stream.reset();
    stream.set_skeleton(c.skeleton);
    scores.begin_clip(c.motion);
    for (std::size_t t = 0; t < c.features.size(); ++t) {
      stream.push(c.features[t], c.head_device[t], true, pose);
      scores.add(pose, c.truth_rotations[t], c.truth_world[t], c.skeleton);
    }
  }
  scores.into(r);
  return r;
}

Result<EvalResult> evaluate(const std::shared_ptr<const BodyModel>& model,
                            const EvalOptions& options, const std::vector<EvalTake>& takes) {
  EvalResult r;
  r.model = options.name;
  Scores scores(model->info().rate_hz);
  for (const EvalTake& take : takes) {
    TrackerOptions to;
    to.skeleton = take.truth.skeleton;
    to.embedding_cadence = options.embedding_cadence;
    auto tracker = BodyTracker::create(model, to);
    if (!tracker) return tracker.error();
    auto source = create_simulated_source(take.truth, take.devices, Playback{}, take.name);
    bool first = true;
    const auto replayed = replay_offline(tracker.value(), *source, [&](const TrackerTick& tick) {
      if (first) scores.begin_clip(take.motion);
      first = false;
      const MotionPose truth = motion_pose_at(take.truth, tick.devices.t_ns);
      scores.add(tick.body, truth.frame.local_rotations, truth.world, take.truth.skeleton);
    });
    if (!replayed) return replayed.error();
    if (first) r.skipped.push_back(take.name + ": too short to give a single tick");
  }
  scores.into(r);
  return r;
}

}  // namespace sparsebody
