// The body the tracker estimates: the 22 joints of the SMPL body in SMPL order, and the
// skeleton (bone offsets) it is drawn on.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "sparsebody/export.hpp"
#include "sparsebody/geometry.hpp"
#include "sparsebody/sample.hpp"

namespace sparsebody::api {

enum class Joint : std::uint8_t {
  pelvis,
  left_hip,
  right_hip,
  spine1,
  left_knee,
  right_knee,
  spine2,
  left_ankle,
  right_ankle,
  spine3,
  left_foot,
  right_foot,
  neck,
  left_collar,
  right_collar,
  head,
  left_shoulder,
  right_shoulder,
  left_elbow,
  right_elbow,
  left_wrist,
  right_wrist,
};
inline constexpr std::size_t kJointCount = 22;

constexpr std::size_t index(Joint j) noexcept {
  return static_cast<std::size_t>(j);
}
constexpr std::size_t index(Device d) noexcept {
  return static_cast<std::size_t>(d);
}

// "pelvis" ... "right_wrist" (product.md's names, as in BVH files and the JSON output); ""
// for a value out of range.
SPARSEBODY_API std::string_view joint_name(Joint joint) noexcept;
SPARSEBODY_API std::optional<Joint> joint_from_name(std::string_view name) noexcept;
// The parent of each joint, -1 for the pelvis; parents precede their children.
SPARSEBODY_API int joint_parent(Joint joint) noexcept;

// Rest offsets of each joint from its parent in the T-pose (identity local rotations, facing
// +Z, Y up, the subject's left = +X), in metres. The pelvis's own offset is unused.
struct SPARSEBODY_API Skeleton {
  std::array<Vec3, kJointCount> offsets{};

  // SMPL's neutral proportions, the head joint about 1.5 m above the feet.
  static Skeleton standard() noexcept;
  // Height of the head joint above the lowest foot joint in the rest pose, metres.
  double head_height() const noexcept;
  // The same proportions scaled so that head_height() is `metres`.
  Skeleton scaled_to_head_height(double metres) const noexcept;
};

enum class DeviceState : std::uint8_t {
  interpolated,  // between two samples of the device
  extrapolated,  // past the device's newest sample, within the extrapolation bound
  lost,          // no usable sample: the pose is the last one the device had
};

// One tick of the tracker.
struct Body {
  std::int64_t t_ns = 0;     // the tick instant, on the samples' clock
  std::uint64_t tick = 0;    // ticks since the stream began (0: its first)
  std::uint64_t stream = 0;  // 1, 2, ...: a clock jump or Tracker::reset() begins a new one
  // Every device was tracked. If not, the joints were computed from a lost device's last
  // pose: show them frozen or not at all, never as tracked.
  bool valid = false;
  // Each joint's pose in the world frame (the skeleton's rest offsets rotated by the
  // joints' rotations, placed so that the head meets the headset).
  std::array<Pose, kJointCount> joints{};
  // Each joint's rotation relative to its parent (the pelvis's: its world rotation).
  std::array<Quat, kJointCount> local_rotations{};
  // Where the devices were at the tick instant, and how that was known.
  std::array<Pose, kDeviceCount> devices{};
  std::array<DeviceState, kDeviceCount> device_states{};
};

}  // namespace sparsebody::api
