// `sparsebody features` against an independent reference: the documented offline tick
// rule and feature formulas, written out directly (full-log scans, doubles, no rings),
// on simulated logs from seeds and motions no other test uses.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/rotation.hpp"
#include "run_cli.hpp"
#include "../support/temp_dir.hpp"
#include "mocap/demo_motion.hpp"
#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"

namespace sparsebody {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args, std::string& output) {
  const testing::CliRun r = testing::run_cli(args);
  output = r.output;
  return r.code;
}

std::vector<std::array<double, 54>> reference_features(const std::vector<DeviceSample>& log,
                                                       double rate) {
  std::array<std::vector<DeviceSample>, 3> dev;
  for (const auto& s : log) dev[index(s.device)].push_back(s);
  TimeNs start = 0, end = 0;
  for (std::size_t d = 0; d < 3; ++d) {
    start = d == 0 ? dev[d].front().t_ns : std::max(start, dev[d].front().t_ns);
    end = d == 0 ? dev[d].back().t_ns : std::min(end, dev[d].back().t_ns);
  }
  std::vector<std::array<double, 54>> out;
  std::array<Pose, 3> prev;
  for (std::int64_t k = 0;; ++k) {
    const TimeNs t = start + std::llround(static_cast<double>(k) * 1e9 / rate);
    if (t > end) break;
    std::array<Pose, 3> pose;
    for (std::size_t d = 0; d < 3; ++d) {
      std::size_t b = 0;
      while (dev[d][b].t_ns < t) ++b;
      if (dev[d][b].t_ns == t) {
        pose[d] = dev[d][b].pose;
      } else {
        const auto& s0 = dev[d][b - 1];
        const auto& s1 = dev[d][b];
        const double w = static_cast<double>(t - s0.t_ns) / static_cast<double>(s1.t_ns - s0.t_ns);
        pose[d] = {(1 - w) * s0.pose.position + w * s1.pose.position,
                   s0.pose.orientation.slerp(w, s1.pose.orientation)};
      }
    }
    std::array<double, 54> f{};
    const double mx = (pose[0].position.x() + pose[1].position.x() + pose[2].position.x()) / 3;
    const double mz = (pose[0].position.z() + pose[1].position.z() + pose[2].position.z()) / 3;
    for (std::size_t d = 0; d < 3; ++d) {
      const Vec3 p = pose[d].position;
      f[3 * d] = p.x() - mx;
      f[3 * d + 1] = p.y();
      f[3 * d + 2] = p.z() - mz;
      const Vec3 v = k == 0 ? Vec3::Zero() : Vec3(p - prev[d].position);
      for (int a = 0; a < 3; ++a) f[9 + 3 * d + a] = v[a];
      const Mat3 r = pose[d].orientation.normalized().toRotationMatrix();
      const Mat3 dr =
          k == 0 ? Mat3::Identity()
                 : Mat3(r * prev[d].orientation.normalized().toRotationMatrix().transpose());
      for (int c = 0; c < 2; ++c)
        for (int row = 0; row < 3; ++row) {
          f[18 + 6 * d + 3 * c + row] = r(row, c);
          f[36 + 6 * d + 3 * c + row] = dr(row, c);
        }
    }
    prev = pose;
    out.push_back(f);
  }
  return out;
}

TEST(FeaturesCli, MatchesTheReferenceOnUnseenLogs) {
  const testing::TempDir temp;
  const fs::path& dir = temp.path();
  int case_no = 0;
  for (const auto& [seed, rate] : {std::pair{1234u, 60.0}, std::pair{98765u, 30.0}}) {
    SimulatorSettings s = default_simulator_settings();
    s.seed = seed;
    s.devices[0].rate_hz = 72.0 + case_no * 18.0;
    s.devices[1].clock_offset_ns = 3.5e6;
    for (auto& d : s.devices) d.dropout_fraction = 0.0;  // gaps are covered elsewhere
    const auto log = simulate_devices(make_demo_motion(4.0 + case_no, 50.0), s);
    const std::string path = (dir / ("log" + std::to_string(case_no++) + ".csv")).string();
    ASSERT_TRUE(write_device_log(path, log).ok());
    std::string out;
    ASSERT_EQ(run("features --log " + path + " --rate " + std::to_string(rate), out), 0) << out;
    const auto ref = reference_features(log, rate);
    std::istringstream lines(out);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line.substr(0, 24), "head_px,head_py,head_pz,");
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 53);
    std::size_t row = 0;
    while (std::getline(lines, line)) {
      ASSERT_LT(row, ref.size());
      std::istringstream cells(line);
      std::string cell;
      for (std::size_t k = 0; k < 54; ++k) {
        ASSERT_TRUE(std::getline(cells, cell, ',')) << row;
        const double v = std::stod(cell);
        // Features are float32: allow float rounding of the reference value.
        EXPECT_NEAR(v, ref[row][k], 2e-7 * std::max(1.0, std::abs(ref[row][k]))) << row << "," << k;
      }
      ++row;
    }
    EXPECT_EQ(row, ref.size());
  }
}

TEST(FeaturesCli, BadLogsFailClearly) {
  const testing::TempDir temp;
  const fs::path& dir = temp.path();
  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "t_ns,device,px,py,pz,qw,qx,qy,qz\n1,head,0,1,0,1,0,0,0\n2,head,0,1,0\n";
  std::string out;
  EXPECT_NE(run("features --log " + bad, out), 0);
  EXPECT_NE(out.find("sparsebody features: error: " + bad + ":3:"), std::string::npos) << out;
  const std::string one = (dir / "one.csv").string();
  std::ofstream(one)
      << "t_ns,device,px,py,pz,qw,qx,qy,qz\n1,head,0,1,0,1,0,0,0\n2,head,0,1,0,1,0,0,0\n";
  EXPECT_NE(run("features --log " + one, out), 0);
  EXPECT_NE(out.find("all three"), std::string::npos) << out;
  EXPECT_NE(run("features --log " + one + " --format npy", out), 0);
}

// Output that cannot be written is an error, not exit 0 with a short file, and a file is
// written whole or not at all.
TEST(FeaturesCli, AFailedWriteIsAnErrorAndLeavesNoFile) {
  const testing::TempDir temp;
  const fs::path& dir = temp.path();
  const std::string log = (dir / "log.csv").string();
  ASSERT_TRUE(write_device_log(log, simulate_devices(make_demo_motion(3.0, 50.0), default_simulator_settings())).ok());
  const std::string target = (dir / "features.csv").string();
  fs::create_directory(target + ".partial");  // cannot be opened as the temporary file
  std::string out;
  EXPECT_NE(run("features --log " + log + " --out " + target, out), 0);
  EXPECT_NE(out.find("features.csv.partial: cannot open for writing"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(target));
  fs::remove(target + ".partial");
  ASSERT_EQ(run("features --log " + log + " --out " + target, out), 0) << out;
  EXPECT_TRUE(fs::exists(target));
  EXPECT_FALSE(fs::exists(target + ".partial"));
  // A device is written, never renamed over (as root, /dev/null.partial renamed onto
  // /dev/null would replace the device node).
  ASSERT_EQ(run("features --log " + log + " --out /dev/null", out), 0) << out;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_FALSE(fs::exists("/dev/null.partial"));
  // Standard output on a full disk (/dev/full refuses every write).
  const std::string err = (dir / "err.txt").string();
  const int code = std::system((std::string(SPARSEBODY_CLI) + " features --log " + log + " --rate 240 > /dev/full 2> " + err).c_str());
  EXPECT_NE(code, 0);
  std::ifstream e(err);
  const std::string said((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("standard output: write failed"), std::string::npos) << said;
}

TEST(CalibrateCli, WritesACalibrationFile) {
  const testing::TempDir temp;
  const fs::path& dir = temp.path();
  const std::string log = (dir / "log.csv").string();
  ASSERT_TRUE(write_device_log(
                  log, simulate_devices(make_demo_motion(4.0, 30.0), default_simulator_settings()))
                  .ok());
  std::string out;
  ASSERT_EQ(run("calibrate --log " + log + " --out " + (dir / "c.toml").string(), out), 0) << out;
  EXPECT_NE(out.find("standing headset height"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "c.toml"));
}

}  // namespace
}  // namespace sparsebody
