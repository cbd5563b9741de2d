// The streaming API of the embedded model: push one tick's features (and the headset's
// position, for anchoring), get the full-body pose back. Sizes are fixed at load; a tick
// allocates nothing.
#pragma once

#include <array>
#include <memory>

#include "core/forward_kinematics.hpp"
#include "model/networks.hpp"

namespace sparsebody {

struct BodyPose {
  std::array<Quat, kJointCount> local_rotations;  // joint 0: root global orientation
  JointPoses world;                               // head-anchored world joint poses
  JointPoses pelvis_fixed;                        // same pose with the pelvis at the origin
  bool valid = false;                             // every device was tracked this tick
};

class BodyEstimator {
 public:
  // Loads the weight file; the skeleton is the user's (standard, calibrated, or a take's).
  static Result<BodyEstimator> load(const std::string& path, const Skeleton& skeleton);
  static Result<BodyEstimator> from_file(ModelFile file, const Skeleton& skeleton);
  // The non-learnt IK baseline (model/ik_baseline.hpp) behind the same interface.
  static BodyEstimator ik_baseline(const Skeleton& skeleton);

  void reset();
  void set_skeleton(const Skeleton& s) { skeleton_ = s; }
  // Default: the architecture's me_cadence. 1 = every tick.
  void set_embedding_cadence(int ticks) { network_->set_embedding_cadence(ticks); }
  int embedding_cadence() const { return network_->embedding_cadence(); }
  // One tick. `head_device` is the headset's world position this tick.
  void push(const FeatureFrame& features, const Vec3& head_device, bool input_valid, BodyPose& out);

  // Null for the IK baseline, which has no weight file.
  const ModelFile* file() const { return file_.get(); }

 private:
  std::unique_ptr<ModelFile> file_;
  std::unique_ptr<PoseNetwork> network_;
  Skeleton skeleton_;
  ModelWindow window_;
  PoseVector pose_{};
  MotionFrame frame_;
};

// Decodes 22 x 6D into local rotations (Gram-Schmidt, core/rotation.hpp).
void decode_pose(const PoseVector& pose, std::array<Quat, kJointCount>& rotations);

// Shifts pelvis-fixed joints so that the predicted headset (head joint pose times the
// default mounting) lands on the observed headset position.
void anchor_to_head(const JointPoses& pelvis_fixed, const Vec3& head_device, JointPoses& world);

}  // namespace sparsebody
