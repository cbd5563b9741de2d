#include "mocap/retarget.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "mocap/bvh_reader.hpp"
#include "mocap/demo_motion.hpp"
#include "source_bvh_fixture.hpp"

namespace sparsebody {
namespace {

constexpr std::array<Joint, 3> kEffectors = {Joint::head, Joint::left_wrist, Joint::right_wrist};

struct Retargeted {
  BvhDocument doc;
  RetargetResult result;
};

Retargeted retarget_fixture(const Motion& truth, const testing::SourceSkeletonSpec& spec) {
  auto doc = parse_bvh(testing::make_source_bvh(truth, spec), spec.scheme + ".bvh");
  EXPECT_TRUE(doc.ok()) << doc.error().message;
  auto r = retarget_to_canonical(doc.value());
  EXPECT_TRUE(r.ok()) << r.error().message;
  return {doc.value(), r.value()};
}

class RetargetEachScheme : public ::testing::TestWithParam<testing::SourceSkeletonSpec> {};

TEST_P(RetargetEachScheme, DetectsTheScheme) {
  const auto spec = GetParam();
  const auto r = retarget_fixture(make_demo_motion(3.0, 30.0), spec);
  EXPECT_EQ(r.result.report.scheme, spec.scheme);
  EXPECT_EQ(r.result.motion.frames.size(), 91u);
  EXPECT_NEAR(r.result.motion.frame_rate, 30.0, 1e-6);
}

TEST_P(RetargetEachScheme, KeepsHeadAndWristWorldPositionsWithinOneMillimetre) {
  const auto spec = GetParam();
  const auto r = retarget_fixture(make_demo_motion(6.0, 30.0), spec);
  const double scale = metres_per_unit(r.result.report.unit);
  std::vector<Pose> src;
  double worst = 0.0;
  for (std::size_t f = 0; f < r.doc.frame_count(); ++f) {
    r.doc.world_poses(r.doc.frame(f), src);
    const JointPoses fk = forward_kinematics(r.result.motion.skeleton, r.result.motion.frames[f]);
    for (Joint e : kEffectors) {
      const std::string& name =
          spec.joints[std::find_if(spec.joints.begin(), spec.joints.end(),
                                   [&](const auto& j) {
                                     return j.canonical == static_cast<int>(index(e));
                                   }) -
                      spec.joints.begin()]
              .name;
      const Vec3 want = src[r.doc.find_joint(name)].position * scale;
      worst = std::max(worst, (fk[index(e)].position - want).norm());
    }
  }
  EXPECT_LT(worst, 1e-3) << spec.scheme;
  EXPECT_NEAR(r.result.report.max_effector_error_m, worst, 1e-9);
}

TEST_P(RetargetEachScheme, KeepsHeadAndWristWorldOrientationsUpToAConstant) {
  const auto spec = GetParam();
  const Motion truth = make_demo_motion(6.0, 30.0);
  const auto r = retarget_fixture(truth, spec);
  std::vector<Pose> src;
  for (Joint e : kEffectors) {
    const auto it = std::find_if(spec.joints.begin(), spec.joints.end(), [&](const auto& j) {
      return j.canonical == static_cast<int>(index(e));
    });
    const int k = r.doc.find_joint(it->name);
    std::optional<Quat> constant;
    double worst_drift = 0.0;
    double worst_vs_truth = 0.0;
    for (std::size_t f = 0; f < r.doc.frame_count(); ++f) {
      r.doc.world_poses(r.doc.frame(f), src);
      const JointPoses fk = forward_kinematics(r.result.motion.skeleton, r.result.motion.frames[f]);
      const Quat c = src[k].orientation.conjugate() * fk[index(e)].orientation;
      if (!constant) constant = c;
      worst_drift = std::max(worst_drift, angle_between(c, *constant));
      const JointPoses true_fk = forward_kinematics(truth.skeleton, truth.frames[f]);
      worst_vs_truth = std::max(
          worst_vs_truth, angle_between(fk[index(e)].orientation, true_fk[index(e)].orientation));
    }
    EXPECT_LT(worst_drift, 1e-6) << spec.scheme << " " << kJointNames[index(e)];
    // Identity-framed T-pose sources align exactly. Arbitrary bone frames are aligned
    // from body geometry averaged over the take, which is off by the take's average
    // bend of joints that have no geometry of their own (the demo's right wrist bends
    // up to 15 degrees while reaching).
    const double tolerance = spec.random_bone_frames ? 15.0 * M_PI / 180.0 : 1e-6;
    EXPECT_LT(worst_vs_truth, tolerance) << spec.scheme << " " << kJointNames[index(e)];
  }
}

TEST_P(RetargetEachScheme, BodyOrientationTracksTheTruth) {
  const auto spec = GetParam();
  const Motion truth = make_demo_motion(6.0, 30.0);
  const auto r = retarget_fixture(truth, spec);
  for (Joint j : {Joint::pelvis, Joint::spine3, Joint::left_knee, Joint::right_elbow}) {
    double worst = 0.0;
    for (std::size_t f = 0; f < truth.frames.size(); ++f) {
      const JointPoses a = forward_kinematics(r.result.motion.skeleton, r.result.motion.frames[f]);
      const JointPoses b = forward_kinematics(truth.skeleton, truth.frames[f]);
      worst = std::max(worst, angle_between(a[index(j)].orientation, b[index(j)].orientation));
    }
    EXPECT_LT(worst, 20.0 * M_PI / 180.0) << spec.scheme << " " << kJointNames[index(j)];
  }
}

INSTANTIATE_TEST_SUITE_P(Sources, RetargetEachScheme,
                         ::testing::ValuesIn(testing::all_source_specs()),
                         [](const auto& param_info) { return param_info.param.scheme; });

TEST(Retarget, FillsJointsTheSourceLacks) {
  const auto r = retarget_fixture(make_demo_motion(2.0, 30.0), testing::bandai_namco_spec());
  ASSERT_EQ(r.result.report.filled.size(), 1u);
  EXPECT_EQ(r.result.report.filled[0], Joint::spine2);
  // The filled spine2 sits between spine1 and spine3.
  const JointPoses p = forward_kinematics(r.result.motion.skeleton, r.result.motion.frames[10]);
  const Vec3 mid = 0.5 * (p[index(Joint::spine1)].position + p[index(Joint::spine3)].position);
  EXPECT_LT((p[index(Joint::spine2)].position - mid).norm(), 1e-6);
}

TEST(Retarget, FillsMissingFeetAndCollars) {
  auto spec = testing::mixamo_spec();
  std::erase_if(spec.joints, [](const auto& j) {
    return j.name.find("ToeBase") != std::string::npos ||
           j.name.find("Shoulder") != std::string::npos;
  });
  for (auto& j : spec.joints)
    if (j.name.find("Arm") != std::string::npos && j.name.find("Fore") == std::string::npos)
      j.parent = "mixamorig:Spine2";
  const auto r = retarget_fixture(make_demo_motion(2.0, 30.0), spec);
  EXPECT_EQ(r.result.report.filled.size(), 4u);
  EXPECT_LT(r.result.report.max_effector_error_m, 1e-3);
  const JointPoses p = forward_kinematics(r.result.motion.skeleton, r.result.motion.frames[0]);
  // A filled foot is ahead of (and not above) its ankle.
  const Vec3 foot = p[index(Joint::left_foot)].position - p[index(Joint::left_ankle)].position;
  EXPECT_GT(foot.z(), 0.05);
  EXPECT_LT(foot.y(), 0.02);
}

TEST(Retarget, UnknownSkeletonListsWhatItCouldNotMap) {
  std::string text = testing::make_source_bvh(make_demo_motion(1.0, 30.0), testing::cmu_spec());
  for (const std::string from : {"JOINT LeftForeArm", "JOINT Head"}) {
    text.replace(text.find(from), from.size(), from + "Bone");
  }
  auto doc = parse_bvh(text, "odd.bvh");
  ASSERT_TRUE(doc.ok());
  auto r = retarget_to_canonical(doc.value());
  ASSERT_FALSE(r.ok());
  const std::string& e = r.error().message;
  EXPECT_NE(e.find("odd.bvh: unknown skeleton"), std::string::npos) << e;
  EXPECT_NE(e.find("left_elbow (cmu expects 'LeftForeArm')"), std::string::npos) << e;
  EXPECT_NE(e.find("head (cmu expects 'Head')"), std::string::npos) << e;
  EXPECT_NE(e.find("LeftForeArmBone"), std::string::npos) << e;
}

TEST(Retarget, RejectsAHierarchyThatContradictsTheNames) {
  // Swap the forearms' names: "LeftForeArm" now hangs under RightArm.
  std::string text = testing::make_source_bvh(make_demo_motion(1.0, 30.0), testing::cmu_spec());
  const auto rename = [&](const std::string& from, const std::string& to) {
    text.replace(text.find("JOINT " + from), from.size() + 6, "JOINT " + to);
  };
  rename("LeftForeArm", "Tmp");
  rename("RightForeArm", "LeftForeArm");
  rename("Tmp", "RightForeArm");
  auto doc = parse_bvh(text, "swap.bvh");
  ASSERT_TRUE(doc.ok()) << doc.error().message;
  auto r = retarget_to_canonical(doc.value());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("is not below"), std::string::npos) << r.error().message;
}

TEST(Retarget, UnitAndSchemeOverrides) {
  auto doc = parse_bvh(
      testing::make_source_bvh(make_demo_motion(1.0, 30.0), testing::mixamo_spec()), "m.bvh");
  ASSERT_TRUE(doc.ok());
  RetargetOptions o;
  o.unit = LengthUnit::centimetres;
  auto r = retarget_to_canonical(doc.value(), o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.value().motion.skeleton.head_height(),
              make_demo_motion(1.0, 30.0).skeleton.head_height() * 0.01, 1e-3);
  o.scheme = "bandai_namco";
  auto wrong = retarget_to_canonical(doc.value(), o);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("closest naming scheme: bandai_namco"), std::string::npos);
  o.scheme = "nonsense";
  EXPECT_NE(retarget_to_canonical(doc.value(), o).error().message.find("known schemes"),
            std::string::npos);
}

}  // namespace
}  // namespace sparsebody
