#include "mocap/bvh_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rotation.hpp"

namespace sparsebody {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Two joints, unusual rotation orders, an End Site; values worked out by hand below.
constexpr const char* kTwoJoints =
    "HIERARCHY\n"
    "ROOT Base\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
    "\tJOINT Arm\n"
    "\t{\n"
    "\t\tOFFSET 10 0 0\n"
    "\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 5 0 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "1 2 3 90 0 0 10 0 0 0 0 0\n"
    "0 0 0 0 90 0 0 20 0 0 90 0\n";

Result<BvhDocument> parse(const std::string& text) {
  return parse_bvh(text, "test.bvh");
}

std::string error_of(const std::string& text) {
  auto r = parse(text);
  EXPECT_FALSE(r.ok()) << "expected an error";
  return r.ok() ? std::string() : r.error().message;
}

TEST(BvhReader, ParsesHierarchyChannelsAndEndSites) {
  auto r = parse(kTwoJoints);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const BvhDocument& d = r.value();
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[1].name, "Arm");
  EXPECT_EQ(d.joints[1].parent, 0);
  EXPECT_EQ(d.joints[1].first_channel, 6u);
  EXPECT_EQ(d.joints[1].channels[3], BvhChannel::x_rotation);
  EXPECT_TRUE(d.joints[1].has_end_site);
  EXPECT_EQ(d.joints[1].end_site, Vec3(5, 0, 0));
  EXPECT_EQ(d.channel_count, 12u);
  EXPECT_EQ(d.frame_count(), 2u);
  EXPECT_NEAR(d.frame_time, 0.0333333, 1e-12);
}

TEST(BvhReader, WorldPosesMatchHandComputedValues) {
  auto r = parse(kTwoJoints);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::vector<Pose> w;
  // Frame 0: Base at (1,2,3) turned 90 degrees about Y (its +X becomes world -Z); Arm's
  // position channels give (10,0,0) in Base's frame -> world (1,2,3) + (0,0,-10).
  r.value().world_poses(r.value().frame(0), w);
  EXPECT_LT((w[0].position - Vec3(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((w[1].position - Vec3(1, 2, -7)).norm(), 1e-12);
  // Frame 1: Base rotation Y0 X90 Z0; Arm translation (0,20,0) in Base's frame, X90 maps
  // +Y to +Z, so Arm sits at (0,0,20). Arm's own channels: X0 Z90 Y0.
  r.value().world_poses(r.value().frame(1), w);
  EXPECT_LT((w[1].position - Vec3(0, 0, 20)).norm(), 1e-12);
  const Quat expected = axis_angle(Vec3::UnitX(), 90 * kDeg) * axis_angle(Vec3::UnitZ(), 90 * kDeg);
  EXPECT_LT(angle_between(w[1].orientation, expected), 1e-12);
}

TEST(BvhReader, ChannelOrderIsRespected) {
  // Same angles, different orders, different rotations: ZXY vs XYZ.
  const auto make = [](const char* order) {
    return std::string("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 ") + order +
           "\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n30 40 50\n";
  };
  auto zxy = parse(make("Zrotation Xrotation Yrotation"));
  auto xyz = parse(make("Xrotation Yrotation Zrotation"));
  ASSERT_TRUE(zxy.ok() && xyz.ok());
  const Quat qa = zxy.value().local_pose(0, zxy.value().frame(0)).orientation;
  const Quat qb = xyz.value().local_pose(0, xyz.value().frame(0)).orientation;
  const Quat ea = axis_angle(Vec3::UnitZ(), 30 * kDeg) * axis_angle(Vec3::UnitX(), 40 * kDeg) *
                  axis_angle(Vec3::UnitY(), 50 * kDeg);
  const Quat eb = axis_angle(Vec3::UnitX(), 30 * kDeg) * axis_angle(Vec3::UnitY(), 40 * kDeg) *
                  axis_angle(Vec3::UnitZ(), 50 * kDeg);
  EXPECT_LT(angle_between(qa, ea), 1e-12);
  EXPECT_LT(angle_between(qb, eb), 1e-12);
  EXPECT_GT(angle_between(qa, qb), 0.1);
}

TEST(BvhReader, CrlfTabsAndSpacesParseLikeLf) {
  std::string crlf;
  for (char c : std::string(kTwoJoints)) {
    if (c == '\n')
      crlf += "\r\n";
    else if (c == '\t')
      crlf += "  ";
    else
      crlf += c;
  }
  auto a = parse(kTwoJoints);
  auto b = parse(crlf);
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_EQ(a.value().values, b.value().values);
  EXPECT_EQ(b.value().joints[1].name, "Arm");
}

TEST(BvhReader, ZeroAndThreeChannelJoints) {
  auto r = parse(
      "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nJOINT Fixed\n{\nOFFSET 0 1 0\nCHANNELS 0\nJOINT Tip\n{\nOFFSET 0 1 0\n"
      "CHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 0 0 0 0 0 0\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().joints[1].channels.size(), 0u);
  EXPECT_EQ(r.value().joints[2].first_channel, 6u);
  std::vector<Pose> w;
  r.value().world_poses(r.value().frame(0), w);
  EXPECT_LT((w[2].position - Vec3(0, 2, 0)).norm(), 1e-12);
}

TEST(BvhReader, EmptyFile) {
  EXPECT_NE(error_of("").find("test.bvh: the file is empty"), std::string::npos);
  EXPECT_NE(error_of("  \r\n\n").find("empty"), std::string::npos);
}

TEST(BvhReader, TruncatedHierarchyNamesTheLine) {
  const std::string text(kTwoJoints);
  const std::string cut = text.substr(0, text.find("End Site"));
  const std::string e = error_of(cut);
  EXPECT_NE(e.find("test.bvh:"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

TEST(BvhReader, TruncatedMotionSaysHowManyFramesItFound) {
  const std::string text(kTwoJoints);
  const std::string cut = text.substr(0, text.rfind("0 0 0 0 90"));
  const std::string e = error_of(cut);
  EXPECT_NE(e.find("declares 2 frames but the file has 1"), std::string::npos) << e;
}

TEST(BvhReader, WrongChannelCountInHierarchy) {
  std::string text(kTwoJoints);
  text.replace(text.find("CHANNELS 6 Xposition Yposition Zposition Xrotation"), 10, "CHANNELS 5");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("test.bvh:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("declares 5 channels"), std::string::npos) << e;
  std::string text2(kTwoJoints);
  text2.replace(text2.find("CHANNELS 6 Xposition Yposition Zposition Xrotation"), 10, "CHANNELS 7");
  EXPECT_NE(error_of(text2).find("0 to 6"), std::string::npos);
}

TEST(BvhReader, WrongValueCountInAFrameLine) {
  std::string text(kTwoJoints);
  text.replace(text.find("1 2 3 90"), 8, "1 2 90");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("test.bvh:19:"), std::string::npos) << e;
  EXPECT_NE(e.find("has 11 values but the hierarchy declares 12 channels"), std::string::npos) << e;
}

TEST(BvhReader, NanAndInfAreRejectedWithTheirLine) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e999"}) {
    std::string text(kTwoJoints);
    text.replace(text.find("0 0 0 0 90"), 1, bad);
    const std::string e = error_of(text);
    EXPECT_NE(e.find("test.bvh:20:"), std::string::npos) << bad << ": " << e;
    EXPECT_TRUE(e.find("not finite") != std::string::npos ||
                e.find("not a number") != std::string::npos)
        << e;
  }
  std::string text(kTwoJoints);
  text.replace(text.find("OFFSET 10 0 0"), 13, "OFFSET nan 0 0");
  EXPECT_NE(error_of(text).find("test.bvh:8:"), std::string::npos);
}

TEST(BvhReader, OtherMalformedInputs) {
  std::string text(kTwoJoints);
  EXPECT_NE(error_of("ROOT A\n").find("expected 'HIERARCHY'"), std::string::npos);
  text = kTwoJoints;
  text.replace(text.find("Frame Time: 0.0333333"), 21, "Frame Time: 0");
  EXPECT_NE(error_of(text).find("positive"), std::string::npos);
  text = kTwoJoints;
  text.replace(text.find("JOINT Arm"), 9, "JOINT Base");
  EXPECT_NE(error_of(text).find("duplicate joint name 'Base'"), std::string::npos);
  text = kTwoJoints;
  text.replace(text.find("Frames: 2"), 9, "Frames: 1");
  EXPECT_NE(error_of(text).find("more frame lines"), std::string::npos);
  text = kTwoJoints;
  text.replace(text.find("MOTION"), 6, "MOTON!");
  EXPECT_NE(error_of(text).find("MOTION"), std::string::npos);
}

// What an outside probe found crashing the reader, each now a one-line refusal.
TEST(BvhReader, HostileShapesAreRefusedNotCrashedOn) {
  std::string text(kTwoJoints);
  // MOTION after a separator the line scan did not take (a brace; before, a carriage
  // return too): the reader once looked for its line before the start of the buffer.
  text.replace(text.find("}\nMOTION"), 8, "}\rMOTION");
  EXPECT_NE(error_of(text).find("test.bvh:15: expected MOTION"), std::string::npos) << error_of(text);
  text = kTwoJoints;
  text.replace(text.find("}\nMOTION"), 8, "}MOTION");
  EXPECT_NE(error_of(text).find("MOTION must start its own line"), std::string::npos) << error_of(text);
  // Nesting deep enough to overflow the stack of a recursive parser.
  std::string deep = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n";
  for (int i = 1; i < 200000; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\n";
  EXPECT_NE(error_of(deep).find("nested more than 256 deep"), std::string::npos);
  // A frame count the file cannot hold is not reserved for (it once threw bad_alloc).
  text = kTwoJoints;
  text.replace(text.find("Frames: 2"), 9, "Frames: 99999999");
  EXPECT_NE(error_of(text).find("declares 99999999 frames but the file has 2"), std::string::npos)
      << error_of(text);
}

TEST(BvhReader, MissingFileNamesThePath) {
  auto r = read_bvh_file("/nonexistent/walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/nonexistent/walk.bvh: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace sparsebody
