// The evaluation metrics (docs/metrics.md). Every tick of every clip counts; velocities
// and jitter are taken within clips.
#pragma once

#include <array>
#include <cstdint>

#include "model/body_stream.hpp"

namespace sparsebody {

struct Metrics {
  std::size_t clips = 0;
  std::size_t frames = 0;
  double mpjpe_cm = 0;         // 22 joints, pelvis at the origin in both
  double global_mpjpe_cm = 0;  // 22 joints, prediction anchored on the headset
  double legs_mpjpe_cm = 0;    // knees and ankles (4, 5, 7, 8), pelvis-fixed
  double hand_pe_cm = 0;       // wrists (20, 21), anchored
  double mpjve_cms = 0;        // anchored joint velocity error, cm/s
  double jitter = 0;           // predicted anchored joints' jerk, 10^2 m/s^3 (AGRoL)
  double mpjre_deg = 0;        // geodesic, 22 joints (root global, others local)
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(double rate_hz) : rate_(rate_hz) {}
  void begin_clip();
  void add(const BodyPose& pred, const std::array<Quat, kJointCount>& truth_rotations,
           const JointPoses& truth_world, const Skeleton& skeleton);
  Metrics result() const;

 private:
  double rate_;
  std::size_t clips_ = 0, frames_ = 0, velocity_frames_ = 0, jitter_frames_ = 0;
  double mpjpe_ = 0, global_ = 0, legs_ = 0, hands_ = 0, mpjve_ = 0, jitter_ = 0, mpjre_ = 0;
  std::size_t in_clip_ = 0;
  std::array<std::array<Vec3, kJointCount>, 3> history_{};  // last predicted anchored joints
  std::array<Vec3, kJointCount> previous_truth_{};
};

}  // namespace sparsebody
