#include "drivers/device_log/device_log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "mocap/demo_motion.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "../support/temp_dir.hpp"

namespace sparsebody {
namespace {

TEST(DeviceLog, RoundTripIsBitExact) {
  const auto samples = simulate_devices(make_demo_motion(2.0, 60.0), default_simulator_settings());
  const testing::TempDir temp;
  const std::string path = temp.file("log.csv");
  ASSERT_TRUE(write_device_log(path, samples).ok());
  auto back = read_device_log(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(back.value()[k].t_ns, samples[k].t_ns);
    EXPECT_EQ(back.value()[k].device, samples[k].device);
    EXPECT_EQ(back.value()[k].pose.position, samples[k].pose.position);
    EXPECT_EQ(back.value()[k].pose.orientation.coeffs(), samples[k].pose.orientation.coeffs());
  }
}

TEST(DeviceLog, HeaderAndCrlfAndBlankLines) {
  const std::string text =
      "t_ns,device,px,py,pz,qw,qx,qy,qz\r\n"
      "100,head,0,1.6,0,1,0,0,0\r\n"
      "\r\n"
      "110,left_hand,0.2,1,0.1,0.7071,0,0.7071,0\r\n";
  auto r = parse_device_log(text, "a.csv");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r.value().size(), 2u);
  EXPECT_EQ(r.value()[1].device, DeviceRole::left_hand);
  EXPECT_DOUBLE_EQ(r.value()[1].pose.orientation.y(), 0.7071);  // w first in the file
  EXPECT_DOUBLE_EQ(r.value()[1].pose.orientation.w(), 0.7071);
}

std::string error_for_line(const std::string& line) {
  auto r = parse_device_log(
      "t_ns,device,px,py,pz,qw,qx,qy,qz\n100,head,0,1.6,0,1,0,0,0\n" + line + "\n", "b.csv");
  EXPECT_FALSE(r.ok()) << line;
  return r.ok() ? "" : r.error().message;
}

TEST(DeviceLog, MalformedLinesNameTheLine) {
  EXPECT_NE(
      error_for_line("200,head,0,1.6,0,1,0,0").find("b.csv:3: expected 9 comma-separated fields"),
      std::string::npos);
  EXPECT_NE(error_for_line("200,head,0,1.6,0,1,0,0,0,9").find("b.csv:3:"), std::string::npos);
  EXPECT_NE(error_for_line("200,hip,0,1.6,0,1,0,0,0").find("unknown device 'hip'"),
            std::string::npos);
  EXPECT_NE(error_for_line("2.5e3,head,0,1.6,0,1,0,0,0").find("not an integer"), std::string::npos);
  EXPECT_NE(error_for_line("200,head,0,nan,0,1,0,0,0").find("b.csv:3: py is not finite"),
            std::string::npos);
  EXPECT_NE(error_for_line("200,head,0,1.6,inf,1,0,0,0").find("pz is not finite"),
            std::string::npos);
  EXPECT_NE(error_for_line("200,head,0,1.6,x,1,0,0,0").find("pz 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_for_line("200,head,0,1.6,0,0,0,0,0").find("quaternion"), std::string::npos);
  EXPECT_NE(error_for_line("200,head,0,1.6,0,1,0,0,").find("qz '' is not a number"),
            std::string::npos);
}

TEST(DeviceLog, BadHeaderAndEmptyFile) {
  auto r = parse_device_log("time,device,x\n1,head,0\n", "c.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("c.csv:1: expected the header"), std::string::npos);
  auto e = parse_device_log("", "d.csv");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("d.csv: the file is empty"), std::string::npos);
  auto missing = read_device_log("/nonexistent/log.csv");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/log.csv: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace sparsebody
