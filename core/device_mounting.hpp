// Where each device sits relative to the joint that carries it, by default: the
// headset's eyes ahead of the head joint, the controllers' grips ahead of the wrists
// (joint frames of the canonical T-pose: +Y up, +Z forward, subject's left +X). The
// simulator mounts devices here and calibration takes them off again.
#pragma once

#include "core/device_sample.hpp"
#include "core/skeleton.hpp"

namespace sparsebody {

inline Joint device_joint(DeviceRole role) {
  switch (role) {
    case DeviceRole::head:
      return Joint::head;
    case DeviceRole::left_hand:
      return Joint::left_wrist;
    case DeviceRole::right_hand:
      return Joint::right_wrist;
  }
  return Joint::head;
}

inline Pose default_device_offset(DeviceRole role) {
  Pose p;
  switch (role) {
    case DeviceRole::head:
      p.position = Vec3(0.0, 0.08, 0.11);
      break;
    case DeviceRole::left_hand:
      p.position = Vec3(0.08, -0.02, 0.0);
      break;
    case DeviceRole::right_hand:
      p.position = Vec3(-0.08, -0.02, 0.0);
      break;
  }
  return p;
}

}  // namespace sparsebody
