#include "pipeline/calibration.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/rotation.hpp"
#include "core/text_file.hpp"
#include "../support/offline_alignment.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "../support/temp_dir.hpp"

namespace sparsebody {
namespace {

// Stands still with the arms down for 2 s, then holds a T-pose for 2 s.
Motion stand_then_tpose(const Skeleton& skeleton) {
  Motion m;
  m.skeleton = skeleton;
  m.frame_rate = 30.0;
  const auto rest = skeleton.rest_positions();
  const double pelvis_y = kFootJointHeight - std::min(rest[index(Joint::left_foot)].y(),
                                                      rest[index(Joint::left_ankle)].y());
  for (int i = 0; i < 120; ++i) {
    MotionFrame f;
    f.root_position = Vec3(0.1, pelvis_y, 0.4);
    if (i < 60) {
      f.local_rotations[index(Joint::left_shoulder)] = axis_angle(Vec3::UnitZ(), -1.3);
      f.local_rotations[index(Joint::right_shoulder)] = axis_angle(Vec3::UnitZ(), 1.3);
    }
    m.frames.push_back(f);
  }
  return m;
}

testing::OfflineAlignment aligned_devices(const Motion& m) {
  SimulatorSettings s = default_simulator_settings();  // default noise and jitter
  AlignerConfig config;
  config.rate_hz = 60.0;
  return testing::align_offline(simulate_devices(m, s), config);
}

TEST(Calibration, RecoversHeightAndArmSpanFromDevices) {
  Skeleton truth = Skeleton::standard().scaled_to_head_height(1.62);
  for (Joint j : {Joint::left_elbow, Joint::right_elbow, Joint::left_wrist, Joint::right_wrist})
    truth.offsets[index(j)] *= 1.12;  // long arms
  CalibrationEstimator est;
  for (const auto& f : aligned_devices(stand_then_tpose(truth)).frames) est.add(f);
  auto c = est.result();
  ASSERT_TRUE(c.ok()) << c.error().message;
  const double headset =
      1.62 + kFootJointHeight + default_device_offset(DeviceRole::head).position.y();
  EXPECT_NEAR(c.value().headset_height_m, headset, 0.01);
  EXPECT_TRUE(c.value().span_measured);
  EXPECT_GT(est.tpose_frames(), 30u);
  EXPECT_NEAR(c.value().controller_span_m, tpose_controller_span(truth), 0.01);
  EXPECT_NEAR(c.value().skeleton.head_height(), truth.head_height(), 0.01);
  EXPECT_NEAR(tpose_controller_span(c.value().skeleton), tpose_controller_span(truth), 0.01);
}

TEST(Calibration, WithoutATPoseTheSpanComesFromHeight) {
  Motion m = stand_then_tpose(Skeleton::standard().scaled_to_head_height(1.45));
  m.frames.resize(60);
  CalibrationEstimator est;
  for (const auto& f : aligned_devices(m).frames) est.add(f);
  auto c = est.result();
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(c.value().span_measured);
  EXPECT_NEAR(c.value().skeleton.head_height(), 1.45, 0.01);
}

TEST(Calibration, TooLittleDataIsAnError) {
  CalibrationEstimator est;
  AlignedFrame f;
  f.poses[0].position = Vec3(0, 1.7, 0);
  for (int i = 0; i < 5; ++i) est.add(f);
  ASSERT_FALSE(est.result().ok());
  EXPECT_NE(est.result().error().message.find("at least"), std::string::npos);
}

class CalibrationFile : public ::testing::Test {
 protected:
  testing::TempDir temp;
  std::string path = temp.file("calibration.toml");
  void write(const std::string& text) { std::ofstream(path) << text; }
};

TEST_F(CalibrationFile, SavesAndLoadsExactly) {
  Calibration c;
  c.headset_height_m = 1.71;
  c.controller_span_m = 1.62;
  c.span_measured = true;
  c.skeleton = skeleton_for(1.71, 1.62);
  ASSERT_TRUE(save_calibration(path, c).ok());
  auto back = load_calibration(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().headset_height_m, 1.71);
  EXPECT_TRUE(back.value().span_measured);
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_EQ(back.value().skeleton.offsets[j], c.skeleton.offsets[j]) << j;
}

// A save that cannot complete is an error and leaves the previous calibration whole: it is
// written to a temporary name and renamed. (Once a full disk gave a short file and "saved".)
TEST_F(CalibrationFile, AFailedSaveLeavesTheOldFileWhole) {
  Calibration c;
  c.headset_height_m = 1.71;
  c.controller_span_m = 1.62;
  c.skeleton = skeleton_for(1.71, 1.62);
  ASSERT_TRUE(save_calibration(path, c).ok());
  std::filesystem::create_directory(path + ".partial");  // the temporary file cannot be made
  Calibration other = c;
  other.headset_height_m = 1.5;
  const Status failed = save_calibration(path, other);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message.find("calibration.toml.partial"), std::string::npos) << failed.error().message;
  auto back = load_calibration(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().headset_height_m, 1.71);
  // A symlink stays a symlink: the file it names is replaced.
  std::filesystem::remove(path + ".partial");
  const std::string link = temp.file("link.toml");
  std::filesystem::create_symlink(path, link);
  ASSERT_TRUE(save_calibration(link, other).ok());
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(load_calibration(path).value().headset_height_m, 1.5);
  // A full disk (Linux's /dev/full refuses every write with ENOSPC) is an error, not a
  // silently short file.
  const Status full = write_text_file("/dev/full", std::string(1 << 16, 'x'));
  ASSERT_FALSE(full.ok());
  EXPECT_NE(full.error().message.find("disk full"), std::string::npos) << full.error().message;
}

TEST_F(CalibrationFile, BadFilesGiveClearErrors) {
  write("version = 1\nheadset_height_m = [\n");
  auto r = load_calibration(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(path + ":"), std::string::npos) << r.error().message;
  write("version = 1\nheadset_height_m = 7.0\ncontroller_span_m = 1.5\n");
  EXPECT_NE(load_calibration(path).error().message.find("key 'headset_height_m'"),
            std::string::npos);
  write("version = 2\n");
  EXPECT_NE(load_calibration(path).error().message.find("key 'version'"), std::string::npos);
  write("version = 1\nheadset_height_m = 1.7\ncontroller_span_m = 1.5\n[skeleton_offsets_m]\n");
  EXPECT_NE(load_calibration(path).error().message.find("skeleton_offsets_m.pelvis"),
            std::string::npos);
  EXPECT_FALSE(load_calibration("/nonexistent/c.toml").ok());
}

}  // namespace
}  // namespace sparsebody
