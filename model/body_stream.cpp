#include "model/body_stream.hpp"

#include "core/device_mounting.hpp"
#include "core/rotation.hpp"

namespace sparsebody {

void decode_pose(const PoseVector& pose, std::array<Quat, kJointCount>& rotations) noexcept {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    Rot6d r;
    for (std::size_t k = 0; k < kRot6dValues; ++k)
      r[k] = static_cast<double>(pose[kRot6dValues * j + k]);
    rotations[j] = quat_from_rot6d(r);
  }
}

void anchor_to_head(const JointPoses& pelvis_fixed, const Vec3& head_device,
                    JointPoses& world) noexcept {
  const Pose predicted = pelvis_fixed[index(Joint::head)] * default_device_offset(DeviceRole::head);
  const Vec3 shift = head_device - predicted.position;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    world[j] = pelvis_fixed[j];
    world[j].position += shift;
  }
}

BodyStream::BodyStream(std::shared_ptr<const BodyModel> model, const Skeleton& skeleton)
    : model_(std::move(model)), state_(model_->network().make_state()), skeleton_(skeleton) {}

void BodyStream::reset() noexcept {
  window_.clear();
  state_->reset();
}

void BodyStream::push(const FeatureFrame& features, const Vec3& head_device, bool input_valid,
                      BodyPose& out) noexcept {
  window_.push(features);
  model_->network().step(*state_, window_, skeleton_, pose_);
  decode_pose(pose_, out.local_rotations);
  frame_.root_position = Vec3::Zero();
  frame_.local_rotations = out.local_rotations;
  forward_kinematics(skeleton_, frame_, out.pelvis_fixed);
  anchor_to_head(out.pelvis_fixed, head_device, out.world);
  out.valid = input_valid;
}

}  // namespace sparsebody
