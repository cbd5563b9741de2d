// One stream of body poses from one loaded model: push a tick's features (and the
// headset's position, for anchoring), get the full-body pose back. Everything the stream
// carries between ticks (feature window, network state, skeleton) is here and sized at
// construction; the weights stay in the shared BodyModel. A tick allocates nothing.
#pragma once

#include <array>
#include <memory>

#include "core/forward_kinematics.hpp"
#include "model/body_model.hpp"

namespace sparsebody {

struct BodyPose {
  std::array<Quat, kJointCount> local_rotations;  // joint 0: root global orientation
  JointPoses world;                               // head-anchored world joint poses
  JointPoses pelvis_fixed;                        // same pose with the pelvis at the origin
  bool valid = false;                             // every device was tracked this tick
};

class BodyStream {
 public:
  // `skeleton` is the user's (standard, calibrated, or a take's).
  BodyStream(std::shared_ptr<const BodyModel> model, const Skeleton& skeleton);

  // A new stream: the next push is its first tick.
  void reset() noexcept;
  void set_skeleton(const Skeleton& s) noexcept { skeleton_ = s; }
  const Skeleton& skeleton() const { return skeleton_; }
  // Ticks between motion embeddings; 0: the architecture's me_cadence; 1: every tick.
  void set_embedding_cadence(int ticks) noexcept { state_->set_embedding_cadence(ticks); }
  int embedding_cadence() const noexcept { return state_->embedding_cadence(); }

  // One tick. `head_device` is the headset's world position this tick.
  void push(const FeatureFrame& features, const Vec3& head_device, bool input_valid,
            BodyPose& out) noexcept;

  const BodyModel& model() const { return *model_; }
  const std::shared_ptr<const BodyModel>& shared_model() const { return model_; }

 private:
  std::shared_ptr<const BodyModel> model_;
  std::unique_ptr<NetworkState> state_;
  Skeleton skeleton_;
  ModelWindow window_;
  PoseVector pose_{};
  MotionFrame frame_;
};

// Decodes 22 x 6D into local rotations (Gram-Schmidt, core/rotation.hpp).
void decode_pose(const PoseVector& pose, std::array<Quat, kJointCount>& rotations) noexcept;

// Shifts pelvis-fixed joints so that the predicted headset (head joint pose times the
// default mounting) lands on the observed headset position.
void anchor_to_head(const JointPoses& pelvis_fixed, const Vec3& head_device,
                    JointPoses& world) noexcept;

}  // namespace sparsebody
