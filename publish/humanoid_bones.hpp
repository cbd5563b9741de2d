// The canonical joints under Unity's HumanBodyBones names (protocol-facts.md §1.5), which
// VMC receivers look bones up by. Every one of our 22 joints has a humanoid bone; the
// humanoid's fingers, eyes and jaw have no joint of ours and are not sent.
#pragma once

#include <array>
#include <string_view>

#include "core/skeleton.hpp"

namespace sparsebody {

inline constexpr std::array<std::string_view, kJointCount> kHumanoidBoneNames = {
    "Hips",          // pelvis
    "LeftUpperLeg",  // left_hip
    "RightUpperLeg", // right_hip
    "Spine",         // spine1
    "LeftLowerLeg",  // left_knee
    "RightLowerLeg", // right_knee
    "Chest",         // spine2
    "LeftFoot",      // left_ankle
    "RightFoot",     // right_ankle
    "UpperChest",    // spine3
    "LeftToes",      // left_foot
    "RightToes",     // right_foot
    "Neck",          // neck
    "LeftShoulder",  // left_collar
    "RightShoulder", // right_collar
    "Head",          // head
    "LeftUpperArm",  // left_shoulder
    "RightUpperArm", // right_shoulder
    "LeftLowerArm",  // left_elbow
    "RightLowerArm", // right_elbow
    "LeftHand",      // left_wrist
    "RightHand",     // right_wrist
};

}  // namespace sparsebody
