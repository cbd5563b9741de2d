#include "model/body_estimator.hpp"

#include "core/device_mounting.hpp"
#include "core/rotation.hpp"
#include "model/ik_baseline.hpp"

namespace sparsebody {

void decode_pose(const PoseVector& pose, std::array<Quat, kJointCount>& rotations) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    Rot6d r;
    for (std::size_t k = 0; k < 6; ++k) r[k] = static_cast<double>(pose[6 * j + k]);
    rotations[j] = quat_from_rot6d(r);
  }
}

void anchor_to_head(const JointPoses& pelvis_fixed, const Vec3& head_device, JointPoses& world) {
  const Pose predicted = pelvis_fixed[index(Joint::head)] * default_device_offset(DeviceRole::head);
  const Vec3 shift = head_device - predicted.position;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    world[j] = pelvis_fixed[j];
    world[j].position += shift;
  }
}

Result<BodyEstimator> BodyEstimator::load(const std::string& path, const Skeleton& skeleton) {
  auto file = load_model_file(path);
  if (!file) return file.error();
  return from_file(std::move(file.value()), skeleton);
}

Result<BodyEstimator> BodyEstimator::from_file(ModelFile file, const Skeleton& skeleton) {
  BodyEstimator e;
  e.file_ = std::make_unique<ModelFile>(std::move(file));
  auto net = make_network(*e.file_);
  if (!net) return net.error();
  e.network_ = std::move(net.value());
  e.skeleton_ = skeleton;
  return e;
}

BodyEstimator BodyEstimator::ik_baseline(const Skeleton& skeleton) {
  BodyEstimator e;
  e.network_ = make_ik_baseline(skeleton);
  e.skeleton_ = skeleton;
  return e;
}

void BodyEstimator::reset() {
  window_.clear();
  network_->reset();
}

void BodyEstimator::push(const FeatureFrame& features, const Vec3& head_device, bool input_valid,
                         BodyPose& out) {
  window_.push(features);
  network_->step(window_, pose_);
  decode_pose(pose_, out.local_rotations);
  frame_.root_position = Vec3::Zero();
  frame_.local_rotations = out.local_rotations;
  forward_kinematics(skeleton_, frame_, out.pelvis_fixed);
  anchor_to_head(out.pelvis_fixed, head_device, out.world);
  out.valid = input_valid;
}

}  // namespace sparsebody
