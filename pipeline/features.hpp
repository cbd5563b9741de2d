// The 54 sparse motion features X_t (seed eq. 1-4, product.md), in this order:
//   [0, 9)   positions of head, left hand, right hand; horizontally normalised: the
//            frame's mean x and z over the three devices subtracted, y untouched
//   [9, 18)  linear velocities p_t - p_{t-1} in metres per tick, from un-normalised
//            positions (so walking speed survives)
//   [18, 36) 6D rotations [R00, R10, R20, R01, R11, R21] per device
//   [36, 54) 6D of dR = R_t R_{t-1}^T per device
// A device's first tick (after a reset, or after it was lost) has zero velocity and
// identity dR. Column names: feature_column_names(); docs/features.md.
// VelocitySource::normalised (an ablation of the model card, never a default) takes the
// velocities from the horizontally normalised positions instead.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "core/conventions.hpp"
#include "pipeline/aligned_frame.hpp"

namespace sparsebody {

inline constexpr std::size_t kPositionOffset = 0;
inline constexpr std::size_t kVelocityOffset = 9;
inline constexpr std::size_t kRotationOffset = 18;
inline constexpr std::size_t kAngularVelocityOffset = 36;
inline constexpr int kFeatureVersion = 1;

using FeatureFrame = std::array<float, kFeatureCount>;

const std::array<std::string, kFeatureCount>& feature_column_names();

enum class VelocitySource : std::uint8_t { world, normalised };
std::string_view to_string(VelocitySource s);
std::optional<VelocitySource> parse_velocity_source(std::string_view name);

// Stateful: velocities need the previous tick. Allocation-free.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(VelocitySource velocity = VelocitySource::world)
      : velocity_(velocity) {}
  void reset() { has_previous_.fill(false); }
  void compute(const AlignedFrame& frame, FeatureFrame& out);

 private:
  VelocitySource velocity_;
  std::array<Pose, kDeviceCount> previous_;
  std::array<Vec3, kDeviceCount> previous_normalised_;
  std::array<bool, kDeviceCount> has_previous_{};
};

}  // namespace sparsebody
