// VRChat OSC trackers (protocol-facts.md §2): up to 8 joints as
// /tracking/trackers/N/position and /rotation, default 127.0.0.1:9000.
//
// Frames and units (VRChat's OSC trackers page): Unity's frame (core/unity_frame.hpp:
// left-handed, +Y up, 1.0 = 1 m), world space. Rotations are Unity Euler angles in
// degrees, x then y then z, composed as Quaternion.Euler does (q = qY qX qZ), as SlimeVR
// sends them; each is the joint's world orientation relative to our T-pose, which VRChat's
// tracker calibration maps onto the avatar's bones. Tracker N is trackers[N-1]; the
// default is SlimeVR's index map (1 hip, 2/3 left/right foot, 4/5 left/right knee, 6
// chest, 7/8 left/right elbow), so that users' VRChat set-ups carry over.
//
// The head reference: /tracking/trackers/head/position each tick (the head joint, not the
// eyes: VRChat aligns the OSC space onto the avatar's head bone with it) and, when
// enabled, /tracking/trackers/head/rotation as yaw only (0, yaw, 0), which VRChat lerps
// slowly; both are optional (head_position, head_rotation).
//
// A tick whose body is not valid (a device lost) is not sent: VRChat cannot be told that a
// tracker is untracked, so it pauses instead of showing a body guessed from a lost
// device's last pose.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "publish/publisher.hpp"

namespace sparsebody {

inline constexpr std::size_t kVrchatMaxTrackers = 8;

inline constexpr std::uint16_t kVrchatDefaultPort = 9000;  // VRChat's OSC input

struct VrchatOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = kVrchatDefaultPort;
  std::vector<Joint> trackers;  // empty: the default map
  bool head_position = true;
  bool head_rotation = false;
};

std::vector<Joint> default_vrchat_trackers();

Result<std::unique_ptr<Publisher>> create_vrchat_publisher(const VrchatOptions& options);

}  // namespace sparsebody
