#include "pipeline/features.hpp"

#include "core/rotation.hpp"

namespace sparsebody {

const std::array<std::string, kFeatureCount>& feature_column_names() {
  static const std::array<std::string, kFeatureCount> names = [] {
    std::array<std::string, kFeatureCount> n;
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    static constexpr const char* k6d[] = {"r00", "r10", "r20", "r01", "r11", "r21"};
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      const std::string dev(kDeviceNames[d]);
      for (std::size_t a = 0; a < 3; ++a) {
        n[kPositionOffset + 3 * d + a] = dev + "_p" + kAxes[a];
        n[kVelocityOffset + 3 * d + a] = dev + "_v" + kAxes[a];
      }
      for (std::size_t k = 0; k < 6; ++k) {
        n[kRotationOffset + 6 * d + k] = dev + "_" + k6d[k];
        n[kAngularVelocityOffset + 6 * d + k] = dev + "_d" + k6d[k];
      }
    }
    return n;
  }();
  return names;
}

std::string_view to_string(VelocitySource s) {
  return s == VelocitySource::world ? "world" : "normalised";
}

std::optional<VelocitySource> parse_velocity_source(std::string_view name) {
  if (name == "world") return VelocitySource::world;
  if (name == "normalised") return VelocitySource::normalised;
  return std::nullopt;
}

void FeatureExtractor::compute(const AlignedFrame& frame, FeatureFrame& out) {
  if (frame.index == 0) reset();
  double mean_x = 0.0;
  double mean_z = 0.0;
  for (const Pose& p : frame.poses) {
    mean_x += p.position.x();
    mean_z += p.position.z();
  }
  mean_x /= static_cast<double>(kDeviceCount);
  mean_z /= static_cast<double>(kDeviceCount);

  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const Pose& pose = frame.poses[d];
    const bool valid = frame.state[d] != DeviceState::lost;
    const bool first = !has_previous_[d] || !valid;
    const Vec3 normalised(pose.position.x() - mean_x, pose.position.y(),
                          pose.position.z() - mean_z);
    const Vec3 velocity = first ? Vec3::Zero()
                          : velocity_ == VelocitySource::world
                              ? Vec3(pose.position - previous_[d].position)
                              : Vec3(normalised - previous_normalised_[d]);
    const Mat3 r = pose.orientation.toRotationMatrix();
    const Mat3 dr = first ? Mat3::Identity()
                          : Mat3(r * previous_[d].orientation.toRotationMatrix().transpose());
    const Rot6d r6 = rot6d_from_matrix(r);
    const Rot6d dr6 = rot6d_from_matrix(dr);
    for (std::size_t a = 0; a < 3; ++a) {
      out[kPositionOffset + 3 * d + a] = static_cast<float>(normalised[a]);
      out[kVelocityOffset + 3 * d + a] = static_cast<float>(velocity[a]);
    }
    for (std::size_t k = 0; k < 6; ++k) {
      out[kRotationOffset + 6 * d + k] = static_cast<float>(r6[k]);
      out[kAngularVelocityOffset + 6 * d + k] = static_cast<float>(dr6[k]);
    }
    previous_[d] = pose;
    previous_normalised_[d] = normalised;
    has_previous_[d] = valid;
  }
}

}  // namespace sparsebody
