#include "mocap/naming_schemes.hpp"

#include <cctype>
#include <string>

namespace sparsebody {
namespace {

// Canonical order: pelvis, left_hip, right_hip, spine1, left_knee, right_knee, spine2,
// left_ankle, right_ankle, spine3, left_foot, right_foot, neck, left_collar,
// right_collar, head, left_shoulder, right_shoulder, left_elbow, right_elbow,
// left_wrist, right_wrist.
constexpr NamingScheme kSchemes[] = {
    {"sparsebody",
     "sparsebody's own canonical BVH export",
     {"pelvis",     "left_hip",    "right_hip",    "spine1",     "left_knee",     "right_knee",
      "spine2",     "left_ankle",  "right_ankle",  "spine3",     "left_foot",     "right_foot",
      "neck",       "left_collar", "right_collar", "head",       "left_shoulder", "right_shoulder",
      "left_elbow", "right_elbow", "left_wrist",   "right_wrist"},
     true},
    {"bandai_namco",
     "Bandai Namco Research Motion Dataset 1/2",
     {"Hips",       "UpperLeg_L", "UpperLeg_R", "Spine", "LowerLeg_L", "LowerLeg_R",
      "",           "Foot_L",     "Foot_R",     "Chest", "Toes_L",     "Toes_R",
      "Neck",       "Shoulder_L", "Shoulder_R", "Head",  "UpperArm_L", "UpperArm_R",
      "LowerArm_L", "LowerArm_R", "Hand_L",     "Hand_R"}},
    {"cmu",
     "CMU mocap, cgspeed BVH release (Hips/LHipJoint/LeftUpLeg/LeftLeg/LeftFoot)",
     {"Hips",        "LeftUpLeg",    "RightUpLeg",    "LowerBack", "LeftLeg",     "RightLeg",
      "Spine",       "LeftFoot",     "RightFoot",     "Spine1",    "LeftToeBase", "RightToeBase",
      "Neck",        "LeftShoulder", "RightShoulder", "Head",      "LeftArm",     "RightArm",
      "LeftForeArm", "RightForeArm", "LeftHand",      "RightHand"}},
    {"cmu_motionbuilder",
     "CMU mocap, MotionBuilder-friendly release (Hips/LeftHip/LeftKnee/LeftAnkle/LeftToe)",
     {"Hips",      "LeftHip",    "RightHip",    "Chest",         "LeftKnee",     "RightKnee",
      "Chest2",    "LeftAnkle",  "RightAnkle",  "Chest4|Chest3", "LeftToe",      "RightToe",
      "Neck",      "LeftCollar", "RightCollar", "Head",          "LeftShoulder", "RightShoulder",
      "LeftElbow", "RightElbow", "LeftWrist",   "RightWrist"}},
    {"mixamo",
     "Adobe Mixamo (mixamorig: prefix)",
     {"Hips",        "LeftUpLeg",    "RightUpLeg",    "Spine",    "LeftLeg",     "RightLeg",
      "Spine1",      "LeftFoot",     "RightFoot",     "Spine2",   "LeftToeBase", "RightToeBase",
      "Neck",        "LeftShoulder", "RightShoulder", "Head",     "LeftArm",     "RightArm",
      "LeftForeArm", "RightForeArm", "LeftHand",      "RightHand"}},
    {"lafan1",
     "Ubisoft La Forge Animation Dataset (LAFAN1)",
     {"Hips",        "LeftUpLeg",    "RightUpLeg",    "Spine",    "LeftLeg", "RightLeg",
      "Spine1",      "LeftFoot",     "RightFoot",     "Spine2",   "LeftToe", "RightToe",
      "Neck",        "LeftShoulder", "RightShoulder", "Head",     "LeftArm", "RightArm",
      "LeftForeArm", "RightForeArm", "LeftHand",      "RightHand"}},
};

}  // namespace

std::span<const NamingScheme> naming_schemes() {
  return kSchemes;
}

bool joint_is_required(Joint j) {
  switch (j) {
    case Joint::spine1:
    case Joint::spine2:
    case Joint::spine3:
    case Joint::neck:
    case Joint::left_collar:
    case Joint::right_collar:
    case Joint::left_foot:
    case Joint::right_foot:
      return false;
    default:
      return true;
  }
}

std::string normalised_joint_name(std::string_view name) {
  const std::size_t colon = name.rfind(':');
  if (colon != std::string_view::npos) name.remove_prefix(colon + 1);
  std::string out(name);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace sparsebody
