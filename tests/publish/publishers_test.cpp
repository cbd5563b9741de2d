// The publishers over real loopback sockets, decoded with liblo.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numbers>
#include <set>

#include "core/forward_kinematics.hpp"
#include "core/text_file.hpp"
#include "mocap/demo_motion.hpp"
#include "mocap/motion_loader.hpp"
#include "publish/bvh_recorder.hpp"
#include "publish/humanoid_bones.hpp"
#include "publish/humanoid_rest.hpp"
#include "publish/osc_publisher.hpp"
#include "core/unity_frame.hpp"
#include "publish/vmc_publisher.hpp"
#include "publish/vrchat_publisher.hpp"
#include "tests/support/osc_decode.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/udp_receiver.hpp"

namespace sparsebody {
namespace {

using testing::OscMessage;

// A tick whose body is `frame` on `skeleton`.
TrackerTick tick_of(const Skeleton& skeleton, const MotionFrame& frame) {
  TrackerTick t;
  t.has_body = true;
  t.body.valid = true;
  t.body.local_rotations = frame.local_rotations;
  forward_kinematics(skeleton, frame, t.body.world);
  t.devices.t_ns = 5'000'000'000;
  t.devices.index = 7;
  t.due_ns = 5'010'000'000;
  t.stream = 1;
  return t;
}

std::vector<OscMessage> receive_all(testing::UdpReceiver& rx, std::size_t datagrams,
                                    std::size_t max_bytes) {
  std::vector<OscMessage> all;
  for (std::size_t k = 0; k < datagrams; ++k) {
    auto d = rx.receive();
    EXPECT_TRUE(d.has_value()) << "datagram " << k << " did not arrive";
    if (!d) break;
    EXPECT_LE(d->size(), max_bytes);
    EXPECT_TRUE(testing::decode_osc_packet(*d, all));
  }
  return all;
}

const OscMessage* find(const std::vector<OscMessage>& all, std::string_view address,
                       std::string_view first_string = {}) {
  for (const auto& m : all)
    if (m.address == address && (first_string.empty() || m.args[0].s == first_string)) return &m;
  return nullptr;
}

// The avatar a VMC receiver would pose from the messages: FK over the humanoid hierarchy
// (the same parents as ours) in Unity's frame, from the root.
struct Avatar {
  std::array<Quat, kJointCount> rotation;  // world
  std::array<Vec3, kJointCount> position;  // world
};

// Bones not sent are skipped: a bone's parent is then its nearest ancestor that was sent.
Avatar pose_avatar(const std::vector<OscMessage>& all) {
  Avatar a;
  std::array<bool, kJointCount> sent{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const OscMessage* m = find(all, "/VMC/Ext/Bone/Pos", kHumanoidBoneNames[j]);
    sent[j] = m != nullptr;
    if (!m) continue;
    const Vec3 p(m->args[1].f, m->args[2].f, m->args[3].f);
    const Quat q(m->args[7].f, m->args[4].f, m->args[5].f, m->args[6].f);  // sent x y z w
    int parent = kJointParents[j];
    while (parent >= 0 && !sent[static_cast<std::size_t>(parent)])
      parent = kJointParents[static_cast<std::size_t>(parent)];
    if (parent < 0) {
      a.rotation[j] = q;
      a.position[j] = p;
    } else {
      const auto pj = static_cast<std::size_t>(parent);
      a.rotation[j] = a.rotation[pj] * q;
      a.position[j] = a.position[pj] + a.rotation[pj] * p;
    }
  }
  return a;
}

std::vector<OscMessage> send_vmc(const TrackerTick& tick, const Skeleton& s, bool calibrated,
                                 bool optional_bones = true) {
  testing::UdpReceiver rx;
  auto p = create_vmc_publisher({"127.0.0.1", rx.port(), 1500, optional_bones});
  EXPECT_TRUE(p) << p.error().message;
  p.value()->publish(tick, PublishContext{&s, calibrated, 4'000'000'000});
  EXPECT_EQ(p.value()->stats().send.datagrams, 2u);
  return receive_all(rx, 2, 1500);
}

TEST(VmcPublisher, SendsTheWholeHumanoidInTwoBundles) {
  const Skeleton s = Skeleton::standard();
  MotionFrame rest;
  rest.root_position = Vec3(0.2, 0.95, -1.0);
  const auto all = send_vmc(tick_of(s, rest), s, true);

  const OscMessage* ok = find(all, "/VMC/Ext/OK");
  ASSERT_NE(ok, nullptr);
  EXPECT_EQ(ok->types, "iiii");
  EXPECT_EQ(ok->args[0].i, 1);  // loaded
  EXPECT_EQ(ok->args[1].i, 3);  // calibrated
  EXPECT_EQ(ok->args[3].i, 1);  // tracking
  const OscMessage* t = find(all, "/VMC/Ext/T");
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->args[0].f, 1.01, 1e-6);
  const OscMessage* root = find(all, "/VMC/Ext/Root/Pos", "root");
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->types, "sfffffff");

  // Unity's HumanBodyBones names (protocol-facts.md §1.5), written out independently here.
  const std::set<std::string> expected = {
      "Hips", "Spine", "Chest", "UpperChest", "Neck", "Head", "LeftShoulder", "RightShoulder",
      "LeftUpperArm", "RightUpperArm", "LeftLowerArm", "RightLowerArm", "LeftHand", "RightHand",
      "LeftUpperLeg", "RightUpperLeg", "LeftLowerLeg", "RightLowerLeg", "LeftFoot", "RightFoot",
      "LeftToes", "RightToes"};
  std::set<std::string> bones;
  for (const auto& m : all) {
    if (m.address != "/VMC/Ext/Bone/Pos") continue;
    ASSERT_EQ(m.types, "sfffffff");
    bones.insert(m.args[0].s);
  }
  EXPECT_EQ(bones, expected);
  // Hips at the pelvis, mirrored into Unity's frame; the left arm hangs off to the avatar's
  // left (-X), the head is above the neck.
  const OscMessage* hips = find(all, "/VMC/Ext/Bone/Pos", "Hips");
  EXPECT_NEAR(hips->args[1].f, -0.2, 1e-6);
  EXPECT_NEAR(hips->args[2].f, 0.95, 1e-6);
  EXPECT_NEAR(hips->args[3].f, -1.0, 1e-6);
  EXPECT_LT(find(all, "/VMC/Ext/Bone/Pos", "LeftUpperArm")->args[1].f, -0.05);
  EXPECT_GT(find(all, "/VMC/Ext/Bone/Pos", "RightUpperArm")->args[1].f, 0.05);
  EXPECT_GT(find(all, "/VMC/Ext/Bone/Pos", "Head")->args[2].f, 0.03);
}

// A body whose bones point along the humanoid reference pose (spine and neck up, arms out,
// legs down) arrives as identity on every bone: the avatar's own T-pose.
TEST(VmcPublisher, TheReferencePoseArrivesAsIdentity) {
  const Skeleton s = Skeleton::standard();
  RestCorrections c;
  humanoid_rest_corrections(s, c);
  MotionFrame f;
  for (std::size_t j = 1; j < kJointCount; ++j)
    f.local_rotations[j] = c[static_cast<std::size_t>(kJointParents[j])] * c[j].conjugate();
  // The neck is one of the corrected bones: SMPL's leans forward by tens of degrees.
  EXPECT_GT(c[index(Joint::neck)].angularDistance(Quat::Identity()), 0.5);
  const auto all = send_vmc(tick_of(s, f), s, false);
  for (const auto& m : all) {
    if (m.address != "/VMC/Ext/Bone/Pos") continue;
    EXPECT_NEAR(m.args[4].f, 0, 1e-6) << m.args[0].s;
    EXPECT_NEAR(m.args[5].f, 0, 1e-6) << m.args[0].s;
    EXPECT_NEAR(m.args[6].f, 0, 1e-6) << m.args[0].s;
    EXPECT_NEAR(std::abs(m.args[7].f), 1, 1e-6) << m.args[0].s;
  }
  // ... and upright: the avatar's neck-to-head bone is vertical in Unity.
  const Avatar a = pose_avatar(all);
  const Vec3 neck = (a.position[index(Joint::head)] - a.position[index(Joint::neck)]).normalized();
  EXPECT_NEAR(neck.y(), 1.0, 1e-5);
}

// The avatar posed from the messages has every joint where the body has it (mirrored into
// Unity), and every corrected bone of an avatar with textbook proportions points the way
// the body's does: the arm raised to the sky, turned, bent.
TEST(VmcPublisher, TheAvatarsBonesPointWhereTheBodysDo) {
  const Skeleton s = Skeleton::standard().scaled_to_head_height(1.62);
  MotionFrame f = make_demo_motion(4.0, 30.0).frames[70];
  f.local_rotations[index(Joint::left_shoulder)] =
      Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));  // +X (our left) to +Y
  f.local_rotations[0] = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitY())) * f.local_rotations[0];
  const TrackerTick tick = tick_of(s, f);
  const auto all = send_vmc(tick, s, false);
  EXPECT_EQ(find(all, "/VMC/Ext/OK")->args[1].i, 0);  // not calibrated
  const Avatar a = pose_avatar(all);
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_LT((a.position[j] - to_unity(tick.body.world[j].position)).norm(), 2e-5) << kJointNames[j];
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const int child = humanoid_bone_child(static_cast<Joint>(j));
    if (child < 0) continue;
    const Vec3 ours = to_unity(Vec3(tick.body.world[static_cast<std::size_t>(child)].position -
                                    tick.body.world[j].position))
                          .normalized();
    const Vec3 avatars = a.rotation[j] * to_unity(humanoid_reference_direction(static_cast<Joint>(j)));
    EXPECT_LT((avatars - ours).norm(), 1e-5) << kJointNames[j];
  }
  // The raised left arm: the avatar's left upper arm (-X at rest in Unity) points up.
  const Vec3 arm = a.rotation[index(Joint::left_shoulder)] * Vec3(-1, 0, 0);
  EXPECT_GT(arm.y(), 0.99);
}

// For avatars without UpperChest and Shoulder bones: the others carry their rotation, so the
// avatar still has every sent joint where the body has it, each bone turned as before.
TEST(VmcPublisher, WithoutTheOptionalBonesTheOthersCarryTheirRotation) {
  const Skeleton s = Skeleton::standard();
  MotionFrame f = make_demo_motion(4.0, 30.0).frames[50];
  f.local_rotations[index(Joint::spine3)] = Quat(Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  f.local_rotations[index(Joint::left_collar)] = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const TrackerTick tick = tick_of(s, f);
  const auto full = send_vmc(tick, s, false, true);
  const auto reduced = send_vmc(tick, s, false, false);
  for (const char* b : {"UpperChest", "LeftShoulder", "RightShoulder"}) {
    EXPECT_NE(find(full, "/VMC/Ext/Bone/Pos", b), nullptr) << b;
    EXPECT_EQ(find(reduced, "/VMC/Ext/Bone/Pos", b), nullptr) << b;
  }
  const Avatar a = pose_avatar(full);
  const Avatar r = pose_avatar(reduced);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (j == index(Joint::spine3) || j == index(Joint::left_collar) || j == index(Joint::right_collar))
      continue;
    EXPECT_LT((r.position[j] - to_unity(tick.body.world[j].position)).norm(), 2e-5) << kJointNames[j];
    EXPECT_LT(r.rotation[j].angularDistance(a.rotation[j]), 1e-5) << kJointNames[j];
  }
}

TEST(VrchatPublisher, SendsSlimeVrsTrackerMapAndTheHead) {
  testing::UdpReceiver rx;
  auto p = create_vrchat_publisher({"127.0.0.1", rx.port(), {}, true, true});
  ASSERT_TRUE(p) << p.error().message;
  const Skeleton s = Skeleton::standard();
  MotionFrame f;
  f.root_position = Vec3(0.5, 0.9, 2.0);
  f.local_rotations[0] = Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()));  // turned left
  const TrackerTick tick = tick_of(s, f);
  p.value()->publish(tick, PublishContext{&s, false, 0});
  const auto all = receive_all(rx, 1, 1500);
  ASSERT_EQ(all.size(), 8u * 2 + 2);
  const Joint map[8] = {Joint::pelvis,     Joint::left_ankle, Joint::right_ankle, Joint::left_knee,
                        Joint::right_knee, Joint::spine3,     Joint::left_elbow,  Joint::right_elbow};
  for (int n = 1; n <= 8; ++n) {
    const std::string base = "/tracking/trackers/" + std::to_string(n);
    const OscMessage* pos = find(all, base + "/position");
    const OscMessage* rot = find(all, base + "/rotation");
    ASSERT_NE(pos, nullptr) << base;
    ASSERT_NE(rot, nullptr) << base;
    EXPECT_EQ(pos->types, "fff");
    const Vec3 expected = to_unity(tick.body.world[index(map[n - 1])].position);
    EXPECT_NEAR(pos->args[0].f, expected.x(), 1e-6);
    EXPECT_NEAR(pos->args[1].f, expected.y(), 1e-6);
    EXPECT_NEAR(pos->args[2].f, expected.z(), 1e-6);
  }
  // The hip tracker: the body turned to its left, a Unity yaw of -90 degrees.
  const OscMessage* hip = find(all, "/tracking/trackers/1/rotation");
  EXPECT_NEAR(hip->args[0].f, 0, 1e-4);
  EXPECT_NEAR(hip->args[1].f, -90, 1e-4);
  EXPECT_NEAR(hip->args[2].f, 0, 1e-4);
  const OscMessage* head = find(all, "/tracking/trackers/head/position");
  ASSERT_NE(head, nullptr);
  EXPECT_NEAR(head->args[1].f, tick.body.world[index(Joint::head)].position.y(), 1e-6);
  const OscMessage* yaw = find(all, "/tracking/trackers/head/rotation");
  ASSERT_NE(yaw, nullptr);
  EXPECT_NEAR(yaw->args[0].f, 0, 1e-6);
  EXPECT_NEAR(yaw->args[1].f, -90, 1e-4);
  EXPECT_NEAR(yaw->args[2].f, 0, 1e-6);
}

// VRChat cannot be told a tracker is untracked: a tick with a lost device is not sent.
TEST(VrchatPublisher, SendsNothingForABodyThatIsNotValid) {
  testing::UdpReceiver rx;
  auto p = create_vrchat_publisher({"127.0.0.1", rx.port(), {}, true, false});
  ASSERT_TRUE(p);
  const Skeleton s = Skeleton::standard();
  TrackerTick lost = tick_of(s, MotionFrame{});
  lost.body.valid = false;
  p.value()->publish(lost, PublishContext{&s, false, 0});
  TrackerTick tracked = tick_of(s, MotionFrame{});
  tracked.body.world[0].position.x() = 0.25;
  p.value()->publish(tracked, PublishContext{&s, false, 0});
  const auto all = receive_all(rx, 1, 1500);  // the first datagram is the valid tick's
  ASSERT_NE(find(all, "/tracking/trackers/1/position"), nullptr);
  EXPECT_NEAR(find(all, "/tracking/trackers/1/position")->args[0].f, -0.25, 1e-6);
  EXPECT_EQ(p.value()->stats().ticks, 1u);
}

TEST(VrchatPublisher, TakesAChosenSetAndRefusesMoreThanEight) {
  testing::UdpReceiver rx;
  auto p = create_vrchat_publisher({"127.0.0.1", rx.port(), {Joint::left_wrist, Joint::pelvis}, false, false});
  ASSERT_TRUE(p);
  const Skeleton s = Skeleton::standard();
  const TrackerTick tick = tick_of(s, MotionFrame{});
  p.value()->publish(tick, PublishContext{&s, false, 0});
  const auto all = receive_all(rx, 1, 1500);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_NEAR(find(all, "/tracking/trackers/1/position")->args[0].f,
              to_unity(tick.body.world[index(Joint::left_wrist)].position).x(), 1e-6);
  EXPECT_EQ(find(all, "/tracking/trackers/head/position"), nullptr);
  std::vector<Joint> nine(9, Joint::pelvis);
  EXPECT_FALSE(create_vrchat_publisher({"127.0.0.1", rx.port(), nine, true, false}));
}

TEST(OscPublisher, SendsTheFrameThenEveryJointInOurFrame) {
  testing::UdpReceiver rx;
  auto p = create_osc_publisher({"127.0.0.1", rx.port(), 1500});
  ASSERT_TRUE(p);
  const Skeleton s = Skeleton::standard();
  MotionFrame f = make_demo_motion(2.0, 30.0).frames[20];
  TrackerTick tick = tick_of(s, f);
  tick.devices.state[2] = DeviceState::lost;
  tick.body.valid = false;
  p.value()->publish(tick, PublishContext{&s, true, 0});
  const auto all = receive_all(rx, 2, 1500);
  ASSERT_EQ(all.size(), 1u + kJointCount);
  EXPECT_EQ(all[0].address, "/sparsebody/frame");
  EXPECT_EQ(all[0].types, "hhiiiiii");
  EXPECT_EQ(all[0].args[0].i, 5'000'000'000);
  EXPECT_EQ(all[0].args[1].i, 7);
  EXPECT_EQ(all[0].args[2].i, 0);  // not valid: the right hand is lost
  EXPECT_EQ(all[0].args[4].i, 1);  // calibrated
  EXPECT_EQ(all[0].args[7].i, 2);  // right hand: lost
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const OscMessage* m = find(all, "/sparsebody/joint/" + std::string(kJointNames[j]));
    ASSERT_NE(m, nullptr) << kJointNames[j];
    const Pose& w = tick.body.world[j];
    EXPECT_NEAR(m->args[0].f, w.position.x(), 1e-6);
    EXPECT_NEAR(m->args[2].f, w.position.z(), 1e-6);
    EXPECT_NEAR(m->args[3].f, w.orientation.w(), 1e-6);
    EXPECT_NEAR(m->args[6].f, w.orientation.z(), 1e-6);
  }
}

TEST(UdpPublishers, SurviveAClosedPortAndCountIt) {
  std::uint16_t port = 0;
  {
    testing::UdpReceiver gone;  // a port nobody listens on once this closes
    port = gone.port();
  }
  auto p = create_vmc_publisher({"127.0.0.1", port, 1500});
  ASSERT_TRUE(p);
  const Skeleton s = Skeleton::standard();
  const TrackerTick tick = tick_of(s, MotionFrame{});
  for (int k = 0; k < 20; ++k) p.value()->publish(tick, PublishContext{&s, false, 0});
  const PublisherStats st = p.value()->stats();
  EXPECT_EQ(st.ticks, 20u);
  EXPECT_GT(st.send.refused, 0u);  // the kernel's ICMP port unreachable, reported on later sends
  EXPECT_EQ(st.send.last_error, ECONNREFUSED);
}

TEST(UdpPublishers, AnUnresolvableHostIsAClearError) {
  auto p = create_osc_publisher({"no-such-host.invalid", 9100, 1500});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("no-such-host.invalid"), std::string::npos);
  EXPECT_FALSE(create_osc_publisher({"127.0.0.1", 9100, 100}));  // datagram limit too small
}

TEST(BvhRecorder, ItsFileReadsBackWithOurImporter) {
  testing::TempDir dir;
  const std::string path = (dir.path() / "body.bvh").string();
  auto p = create_bvh_recorder({path, true, LengthUnit::centimetres, 30.0});
  ASSERT_TRUE(p) << p.error().message;
  const Motion motion = make_demo_motion(3.0, 30.0);
  const Skeleton s = motion.skeleton;
  for (const MotionFrame& f : motion.frames) p.value()->publish(tick_of(s, f), PublishContext{&s, false, 0});
  ASSERT_TRUE(p.value()->close());
  EXPECT_EQ(p.value()->stats().ticks, motion.frames.size());
  auto back = load_canonical_motion(path);
  ASSERT_TRUE(back) << back.error().message;
  const Motion& m = back.value().motion;
  ASSERT_EQ(m.frames.size(), motion.frames.size());
  EXPECT_NEAR(m.frame_rate, 30.0, 1e-6);
  for (std::size_t k = 0; k < m.frames.size(); k += 7) {
    EXPECT_TRUE(m.frames[k].root_position.isApprox(motion.frames[k].root_position, 1e-6));
    for (std::size_t j = 0; j < kJointCount; ++j)
      EXPECT_LT(m.frames[k].local_rotations[j].angularDistance(motion.frames[k].local_rotations[j]), 1e-5)
          << "frame " << k << " joint " << kJointNames[j];
  }
}

TEST(BvhRecorder, KeepsAnExistingRecordingUnlessToldToOverwrite) {
  testing::TempDir dir;
  const std::string path = (dir.path() / "body.bvh").string();
  ASSERT_TRUE(write_text_file(path, "an earlier take"));
  auto kept = create_bvh_recorder({path, false, LengthUnit::centimetres, 30.0});
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept.value()->target(), (dir.path() / "body-2.bvh").string());
  auto next = create_bvh_recorder({path, false, LengthUnit::centimetres, 30.0});
  ASSERT_TRUE(next);
  EXPECT_EQ(next.value()->target(), (dir.path() / "body-3.bvh").string());
  const Skeleton s = Skeleton::standard();
  kept.value()->publish(tick_of(s, MotionFrame{}), PublishContext{&s, false, 0});
  ASSERT_TRUE(kept.value()->close());
  ASSERT_TRUE(next.value()->close());  // nothing recorded: its file goes
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "body-2.bvh"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "body-3.bvh"));
  EXPECT_EQ(read_text_file(path).value(), "an earlier take");
  auto replaced = create_bvh_recorder({path, true, LengthUnit::centimetres, 30.0});
  ASSERT_TRUE(replaced);
  EXPECT_EQ(replaced.value()->target(), path);
  replaced.value()->publish(tick_of(s, MotionFrame{}), PublishContext{&s, false, 0});
  ASSERT_TRUE(replaced.value()->close());
  EXPECT_EQ(read_text_file(path).value().rfind("HIERARCHY", 0), 0u);
}

TEST(BvhRecorder, AnUnwritableFileIsAClearError) {
  auto p = create_bvh_recorder({"/nonexistent-folder/body.bvh", true, LengthUnit::centimetres, 30.0});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("/nonexistent-folder/body.bvh"), std::string::npos);
}

}  // namespace
}  // namespace sparsebody
