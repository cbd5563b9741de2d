#include "eval/metrics.hpp"

#include "core/rotation.hpp"

namespace sparsebody {

void MetricsAccumulator::begin_clip() {
  ++clips_;
  in_clip_ = 0;
}

void MetricsAccumulator::add(const BodyPose& pred,
                             const std::array<Quat, kJointCount>& truth_rotations,
                             const JointPoses& truth_world, const Skeleton& skeleton) {
  MotionFrame f;
  f.local_rotations = truth_rotations;
  const JointPoses truth_fixed = forward_kinematics(skeleton, f);
  double e_local = 0, e_global = 0, e_legs = 0, e_hands = 0, e_rot = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    e_local += (pred.pelvis_fixed[j].position - truth_fixed[j].position).norm();
    e_global += (pred.world[j].position - truth_world[j].position).norm();
    e_rot += angle_between(pred.local_rotations[j], truth_rotations[j]);
  }
  for (Joint j : {Joint::left_knee, Joint::right_knee, Joint::left_ankle, Joint::right_ankle})
    e_legs += (pred.pelvis_fixed[index(j)].position - truth_fixed[index(j)].position).norm();
  for (Joint j : {Joint::left_wrist, Joint::right_wrist})
    e_hands += (pred.world[index(j)].position - truth_world[index(j)].position).norm();
  constexpr auto n = static_cast<double>(kJointCount);
  mpjpe_ += e_local / n;
  global_ += e_global / n;
  legs_ += e_legs / 4.0;
  hands_ += e_hands / 2.0;
  mpjre_ += e_rot / n;
  ++frames_;

  std::array<Vec3, kJointCount> now;
  for (std::size_t j = 0; j < kJointCount; ++j) now[j] = pred.world[j].position;
  if (in_clip_ >= 1) {
    double v = 0;
    for (std::size_t j = 0; j < kJointCount; ++j)
      v += ((now[j] - history_[0][j]) - (truth_world[j].position - previous_truth_[j])).norm();
    mpjve_ += v / n;
    ++velocity_frames_;
  }
  if (in_clip_ >= 3) {  // history_[0] = t-1, [1] = t-2, [2] = t-3
    double jerk = 0;
    for (std::size_t j = 0; j < kJointCount; ++j)
      jerk += (now[j] - 3.0 * history_[0][j] + 3.0 * history_[1][j] - history_[2][j]).norm();
    jitter_ += jerk / n;
    ++jitter_frames_;
  }
  history_[2] = history_[1];
  history_[1] = history_[0];
  history_[0] = now;
  for (std::size_t j = 0; j < kJointCount; ++j) previous_truth_[j] = truth_world[j].position;
  ++in_clip_;
}

Metrics MetricsAccumulator::result() const {
  Metrics m;
  m.clips = clips_;
  m.frames = frames_;
  if (frames_ == 0) return m;
  const auto f = static_cast<double>(frames_);
  m.mpjpe_cm = 100.0 * mpjpe_ / f;
  m.global_mpjpe_cm = 100.0 * global_ / f;
  m.legs_mpjpe_cm = 100.0 * legs_ / f;
  m.hand_pe_cm = 100.0 * hands_ / f;
  m.mpjre_deg = mpjre_ / f * 180.0 / 3.14159265358979323846;
  if (velocity_frames_)
    m.mpjve_cms = 100.0 * rate_ * mpjve_ / static_cast<double>(velocity_frames_);
  if (jitter_frames_)
    m.jitter = rate_ * rate_ * rate_ * jitter_ / static_cast<double>(jitter_frames_) / 100.0;
  return m;
}

}  // namespace sparsebody
