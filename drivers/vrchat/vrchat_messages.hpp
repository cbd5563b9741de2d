// VRChat's head and wrist tracking output to an OSCQuery app (docs/vrchat.md, with the
// sources): /tracking/vrsystem/head/pose, /leftwrist/pose and /rightwrist/pose, each
//   f px, py, pz, f rx, ry, rz
// position in metres and rotation as Unity Euler angles in degrees (Quaternion.Euler:
// about Z, then X, then Y, q = qY qX qZ), in Unity's frame (left-handed, +Y up), decoded
// into a pose in ours (core/unity_frame.hpp). The three become the device roles head,
// left_hand and right_hand.
//
// Anything else under /tracking/ or /avatar/ (VRChat's own traffic, if its plain OSC output
// is pointed here too) is ignored. A pose message with fewer than six floats, a non-finite
// value, a position over 10 km from the origin (VRChat worlds are large, but not that
// large) or an angle beyond +-3600 degrees is refused; arguments past the sixth are
// ignored, as OSC asks of receivers. Any other address is unknown: garbage on this port.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/device_sample.hpp"
#include "core/osc_reader.hpp"

namespace sparsebody {

inline constexpr std::string_view kVrchatHeadPose = "/tracking/vrsystem/head/pose";
inline constexpr std::string_view kVrchatLeftWristPose = "/tracking/vrsystem/leftwrist/pose";
inline constexpr std::string_view kVrchatRightWristPose = "/tracking/vrsystem/rightwrist/pose";
inline constexpr double kVrchatMaxDistanceM = 10'000.0;
inline constexpr double kVrchatMaxAngleDeg = 3600.0;

enum class VrchatDecode : std::uint8_t { pose, ignored, refused, unknown };

enum class VrchatRefusal : std::uint8_t {
  none,
  bad_arguments,  // fewer than 6, or not all f
  not_finite,     // NaN or infinity
  too_far,        // |p| > kVrchatMaxDistanceM
  bad_angle,      // |angle| > kVrchatMaxAngleDeg
};
std::string_view to_string(VrchatRefusal r) noexcept;

struct VrchatDecodeResult {
  VrchatDecode what = VrchatDecode::unknown;
  VrchatRefusal why = VrchatRefusal::none;  // for `refused`
};

// Decodes one checked OSC message; `role` and `pose` are written only for VrchatDecode::pose.
VrchatDecodeResult decode_vrchat_message(const OscMessage& message, DeviceRole& role,
                                         Pose& pose) noexcept;

}  // namespace sparsebody
