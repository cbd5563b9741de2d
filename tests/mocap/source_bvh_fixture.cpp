#include "source_bvh_fixture.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "mocap/bvh_writer.hpp"

namespace sparsebody::testing {
namespace {

constexpr int J(Joint j) {
  return static_cast<int>(index(j));
}

// Adds the limbs shared by every spec, given each scheme's names.
struct LimbNames {
  std::string hip, knee, ankle, toe, collar, shoulder, elbow, wrist;
};

void add_leg(SourceSkeletonSpec& s, const std::string& parent, const LimbNames& n, bool left,
             int channels) {
  s.joints.push_back(
      {n.hip, parent, J(left ? Joint::left_hip : Joint::right_hip), -1, 0, channels});
  s.joints.push_back(
      {n.knee, n.hip, J(left ? Joint::left_knee : Joint::right_knee), -1, 0, channels});
  s.joints.push_back(
      {n.ankle, n.knee, J(left ? Joint::left_ankle : Joint::right_ankle), -1, 0, channels});
  s.joints.push_back(
      {n.toe, n.ankle, J(left ? Joint::left_foot : Joint::right_foot), -1, 0, channels});
}

void add_arm(SourceSkeletonSpec& s, const std::string& parent, const LimbNames& n, bool left,
             int channels) {
  s.joints.push_back(
      {n.collar, parent, J(left ? Joint::left_collar : Joint::right_collar), -1, 0, channels});
  s.joints.push_back({n.shoulder, n.collar, J(left ? Joint::left_shoulder : Joint::right_shoulder),
                      -1, 0, channels});
  s.joints.push_back(
      {n.elbow, n.shoulder, J(left ? Joint::left_elbow : Joint::right_elbow), -1, 0, channels});
  s.joints.push_back(
      {n.wrist, n.elbow, J(left ? Joint::left_wrist : Joint::right_wrist), -1, 0, channels});
}

}  // namespace

SourceSkeletonSpec bandai_namco_spec() {
  SourceSkeletonSpec s;
  s.scheme = "bandai_namco";
  s.units_per_metre = 100.0;
  s.random_bone_frames = true;
  s.top_root = "joint_Root";
  s.joints = {{"Hips", "joint_Root", J(Joint::pelvis), -1, 0, 6},
              {"Spine", "Hips", J(Joint::spine1), -1, 0, 6},
              {"Chest", "Spine", J(Joint::spine3), -1, 0, 6},
              {"Neck", "Chest", J(Joint::neck), -1, 0, 6},
              {"Head", "Neck", J(Joint::head), -1, 0, 6}};
  add_arm(s, "Chest", {"", "", "", "", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L"}, true,
          6);
  add_arm(s, "Chest", {"", "", "", "", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R"}, false,
          6);
  add_leg(s, "Hips", {"UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L", "", "", "", ""}, true, 6);
  add_leg(s, "Hips", {"UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R", "", "", "", ""}, false, 6);
  return s;
}

SourceSkeletonSpec cmu_spec() {
  SourceSkeletonSpec s;
  s.scheme = "cmu";
  s.units_per_metre = 0.45 / 0.0254;
  s.joints = {{"Hips", "", J(Joint::pelvis), -1, 0, 6},
              {"LHipJoint", "Hips", -1, J(Joint::left_hip), 0, 0},
              {"RHipJoint", "Hips", -1, J(Joint::right_hip), 0, 0},
              {"LowerBack", "Hips", J(Joint::spine1), -1, 0, 3},
              {"Spine", "LowerBack", J(Joint::spine2), -1, 0, 3},
              {"Spine1", "Spine", J(Joint::spine3), -1, 0, 3},
              {"Neck", "Spine1", J(Joint::neck), -1, 0, 3},
              {"Neck1", "Neck", -1, J(Joint::head), 8.0, 3},
              {"Head", "Neck1", J(Joint::head), -1, 0, 3}};
  add_leg(s, "LHipJoint", {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "", "", "", ""}, true,
          3);
  add_leg(s, "RHipJoint", {"RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "", "", "", ""},
          false, 3);
  add_arm(s, "Spine1", {"", "", "", "", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"}, true,
          3);
  add_arm(s, "Spine1", {"", "", "", "", "RightShoulder", "RightArm", "RightForeArm", "RightHand"},
          false, 3);
  return s;
}

SourceSkeletonSpec cmu_motionbuilder_spec() {
  SourceSkeletonSpec s;
  s.scheme = "cmu_motionbuilder";
  s.units_per_metre = 1.0 / 0.0254;
  s.joints = {{"Hips", "", J(Joint::pelvis), -1, 0, 6},
              {"Chest", "Hips", J(Joint::spine1), -1, 0, 3},
              {"Chest2", "Chest", J(Joint::spine2), -1, 0, 3},
              {"Chest3", "Chest2", -1, J(Joint::spine3), 6.0, 3},
              {"Chest4", "Chest3", J(Joint::spine3), -1, 0, 3},
              {"Neck", "Chest4", J(Joint::neck), -1, 0, 3},
              {"Head", "Neck", J(Joint::head), -1, 0, 3}};
  add_arm(s, "Chest4", {"", "", "", "", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist"},
          true, 3);
  add_arm(s, "Chest4", {"", "", "", "", "RightCollar", "RightShoulder", "RightElbow", "RightWrist"},
          false, 3);
  add_leg(s, "Hips", {"LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "", "", "", ""}, true, 3);
  add_leg(s, "Hips", {"RightHip", "RightKnee", "RightAnkle", "RightToe", "", "", "", ""}, false, 3);
  return s;
}

SourceSkeletonSpec mixamo_spec() {
  SourceSkeletonSpec s;
  s.scheme = "mixamo";
  s.units_per_metre = 1.0;
  s.joints = {{"mixamorig:Hips", "", J(Joint::pelvis), -1, 0, 6},
              {"mixamorig:Spine", "mixamorig:Hips", J(Joint::spine1), -1, 0, 3},
              {"mixamorig:Spine1", "mixamorig:Spine", J(Joint::spine2), -1, 0, 3},
              {"mixamorig:Spine2", "mixamorig:Spine1", J(Joint::spine3), -1, 0, 3},
              {"mixamorig:Neck", "mixamorig:Spine2", J(Joint::neck), -1, 0, 3},
              {"mixamorig:Head", "mixamorig:Neck", J(Joint::head), -1, 0, 3}};
  const std::string p = "mixamorig:";
  add_arm(s, p + "Spine2",
          {"", "", "", "", p + "LeftShoulder", p + "LeftArm", p + "LeftForeArm", p + "LeftHand"},
          true, 3);
  add_arm(
      s, p + "Spine2",
      {"", "", "", "", p + "RightShoulder", p + "RightArm", p + "RightForeArm", p + "RightHand"},
      false, 3);
  add_leg(s, p + "Hips",
          {p + "LeftUpLeg", p + "LeftLeg", p + "LeftFoot", p + "LeftToeBase", "", "", "", ""}, true,
          3);
  add_leg(s, p + "Hips",
          {p + "RightUpLeg", p + "RightLeg", p + "RightFoot", p + "RightToeBase", "", "", "", ""},
          false, 3);
  return s;
}

SourceSkeletonSpec lafan1_spec() {
  SourceSkeletonSpec s;
  s.scheme = "lafan1";
  s.units_per_metre = 100.0;
  s.random_bone_frames = true;
  s.crlf = true;
  s.joints = {{"Hips", "", J(Joint::pelvis), -1, 0, 6},
              {"Spine", "Hips", J(Joint::spine1), -1, 0, 3},
              {"Spine1", "Spine", J(Joint::spine2), -1, 0, 3},
              {"Spine2", "Spine1", J(Joint::spine3), -1, 0, 3},
              {"Neck", "Spine2", J(Joint::neck), -1, 0, 3},
              {"Head", "Neck", J(Joint::head), -1, 0, 3}};
  add_leg(s, "Hips", {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe", "", "", "", ""}, true, 3);
  add_leg(s, "Hips", {"RightUpLeg", "RightLeg", "RightFoot", "RightToe", "", "", "", ""}, false, 3);
  add_arm(s, "Spine2", {"", "", "", "", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"}, true,
          3);
  add_arm(s, "Spine2", {"", "", "", "", "RightShoulder", "RightArm", "RightForeArm", "RightHand"},
          false, 3);
  return s;
}

std::vector<SourceSkeletonSpec> all_source_specs() {
  return {bandai_namco_spec(), cmu_spec(), cmu_motionbuilder_spec(), mixamo_spec(), lafan1_spec()};
}

std::string make_source_bvh(const Motion& truth, const SourceSkeletonSpec& spec, unsigned seed) {
  const std::size_t n = spec.joints.size();
  std::map<std::string, int> by_name;
  std::vector<int> parent(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    by_name[spec.joints[k].name] = static_cast<int>(k);
    if (!spec.joints[k].parent.empty() && spec.joints[k].parent != spec.top_root)
      parent[k] = by_name.at(spec.joints[k].parent);
  }
  // Rest geometry: every canonical frame is the identity, so source frames are Q_k.
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Quat> q(n, Quat::Identity());
  if (spec.random_bone_frames)
    for (auto& r : q) r = Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
  const auto rest = truth.skeleton.rest_positions();
  std::vector<Vec3> rest_pos(n);
  std::vector<Vec3> offset(n, Vec3::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    const SourceJointSpec& j = spec.joints[k];
    if (j.canonical >= 0) {
      rest_pos[k] = rest[j.canonical];
    } else {
      const int c = j.extra_before;
      rest_pos[k] = rest[kJointParents[c]] + 0.5 * truth.skeleton.offsets[c];
    }
    if (parent[k] >= 0) offset[k] = q[parent[k]].conjugate() * (rest_pos[k] - rest_pos[parent[k]]);
    if (j.channels == 0 && (parent[k] < 0 || !q[k].isApprox(q[parent[k]]) || j.wobble_deg != 0.0))
      throw std::logic_error("a 0-channel fixture joint must not rotate");
  }

  std::ostringstream out;
  const std::string nl = spec.crlf ? "\r\n" : "\n";
  const double u = spec.units_per_metre;
  out << "HIERARCHY" << nl;
  int depth = 0;
  if (!spec.top_root.empty()) {
    out << "ROOT " << spec.top_root << nl << "{" << nl << "\tOFFSET 0 0 0" << nl
        << "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" << nl;
    depth = 1;
  }
  const auto write = [&](auto&& self, std::size_t k, int d) -> void {
    const std::string in(static_cast<std::size_t>(d), '\t');
    const SourceJointSpec& j = spec.joints[k];
    out << in << (parent[k] < 0 && spec.top_root.empty() ? "ROOT " : "JOINT ") << j.name << nl << in
        << "{" << nl;
    out << in << "\tOFFSET " << offset[k].x() * u << " " << offset[k].y() * u << " "
        << offset[k].z() * u << nl;
    if (j.channels == 6)
      out << in << "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" << nl;
    else if (j.channels == 3)
      out << in << "\tCHANNELS 3 Zrotation Xrotation Yrotation" << nl;
    else
      out << in << "\tCHANNELS 0" << nl;
    bool leaf = true;
    for (std::size_t c = 0; c < n; ++c)
      if (parent[c] == static_cast<int>(k)) {
        leaf = false;
        self(self, c, d + 1);
      }
    if (leaf)
      out << in << "\tEnd Site" << nl << in << "\t{" << nl << in << "\t\tOFFSET 0 " << 0.05 * u
          << " 0" << nl << in << "\t}" << nl;
    out << in << "}" << nl;
  };
  write(write, 0, depth);
  if (!spec.top_root.empty()) out << "}" << nl;

  // Channel values in hierarchy order.
  std::vector<std::size_t> order;
  const auto visit = [&](auto&& self, std::size_t k) -> void {
    order.push_back(k);
    for (std::size_t c = 0; c < n; ++c)
      if (parent[c] == static_cast<int>(k)) self(self, c);
  };
  visit(visit, 0);
  out << "MOTION" << nl << "Frames: " << truth.frames.size() << nl
      << "Frame Time: " << 1.0 / truth.frame_rate << nl;
  out.precision(10);
  std::vector<Vec3> previous(n, Vec3::Zero());
  for (std::size_t f = 0; f < truth.frames.size(); ++f) {
    const JointPoses fk = forward_kinematics(truth.skeleton, truth.frames[f]);
    const double t = static_cast<double>(f) / truth.frame_rate;
    std::vector<Quat> world(n);
    for (std::size_t k = 0; k < n; ++k) {
      const SourceJointSpec& j = spec.joints[k];
      if (j.canonical >= 0) {
        world[k] = fk[j.canonical].orientation * q[k];
      } else {
        const double a = j.wobble_deg * std::numbers::pi / 180.0 * std::sin(4.4 * t + 0.3);
        world[k] = fk[kJointParents[j.extra_before]].orientation *
                   axis_angle(Vec3(1.0, 0.3, 0.2), a) * q[k];
      }
    }
    if (!spec.top_root.empty()) out << "0 0 0 0 0 0 ";
    bool first = true;
    for (std::size_t k : order) {
      const SourceJointSpec& j = spec.joints[k];
      const Quat local = parent[k] < 0 ? world[k] : Quat(world[parent[k]].conjugate() * world[k]);
      const Vec3 translation = parent[k] < 0 ? Vec3(fk[0].position) : offset[k];
      if (j.channels == 6) {
        for (int a = 0; a < 3; ++a) out << (first ? "" : " ") << translation[a] * u, first = false;
      }
      if (j.channels >= 3) {
        previous[k] = euler_zxy(local, previous[k]);
        constexpr double kDeg = 180.0 / std::numbers::pi;
        out << (first ? "" : " ") << previous[k].z() * kDeg << " " << previous[k].x() * kDeg << " "
            << previous[k].y() * kDeg;
        first = false;
      }
    }
    out << nl;
  }
  return out.str();
}

}  // namespace sparsebody::testing
