// Runs the real sparsebody binary on fixtures the test writes itself.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../mocap/source_bvh_fixture.hpp"
#include "run_cli.hpp"
#include "../support/temp_dir.hpp"
#include "mocap/demo_motion.hpp"
#include "drivers/device_log/device_log.hpp"

namespace sparsebody {
namespace {

namespace fs = std::filesystem;

using testing::CliRun;
CliRun run(const std::string& args) {
  return testing::run_cli(args);
}

class CliTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return temp_.file(name); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  testing::TempDir temp_;
};

TEST_F(CliTest, HelpForEveryCommand) {
  for (const char* c : {"sim", "convert", "demo", "skeletons"}) {
    const CliRun r = run(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << c;
  }
  EXPECT_NE(run("--help").output.find("sim"), std::string::npos);
  EXPECT_NE(run("").code, 0);
}

TEST_F(CliTest, SimWritesALogFromAnUnseenCmuStyleFile) {
  const std::string bvh = write(
      "cmu.bvh", testing::make_source_bvh(make_demo_motion(3.0, 120.0), testing::cmu_spec(), 9));
  const CliRun r = run("sim --bvh " + bvh + " --out " + path("log.csv") + " --seed 3 --head-hz 72");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("cmu skeleton"), std::string::npos) << r.output;
  auto log = read_device_log(path("log.csv"));
  ASSERT_TRUE(log.ok()) << log.error().message;
  std::size_t heads = 0;
  for (const auto& s : log.value()) heads += s.device == DeviceRole::head;
  EXPECT_NEAR(static_cast<double>(heads), 3.0 * 72.0 * 0.998, 6.0);
  // Same seed, same file.
  ASSERT_EQ(run("sim --bvh " + bvh + " --out " + path("again.csv") + " --seed 3 --head-hz 72").code,
            0);
  std::ifstream a(path("log.csv")), b(path("again.csv"));
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST_F(CliTest, SimBadInputIsOneLineNamingFileAndLine) {
  std::string text = testing::make_source_bvh(make_demo_motion(1.0, 30.0), testing::lafan1_spec());
  text = text.substr(0, text.size() - 200);  // cut mid-frame
  const std::string bvh = write("cut.bvh", text);
  const CliRun r = run("sim --bvh " + bvh + " --out " + path("x.csv"));
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find("sparsebody sim: error: " + bvh + ":"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("x.csv")));

  const CliRun missing = run("sim --bvh " + path("none.bvh") + " --out " + path("x.csv"));
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.output.find("none.bvh: cannot open"), std::string::npos);
  const CliRun empty = run("sim --bvh " + write("empty.bvh", "") + " --out " + path("x.csv"));
  EXPECT_NE(empty.code, 0);
  EXPECT_NE(empty.output.find("empty"), std::string::npos);
  const CliRun bad_rate = run("sim --bvh " + bvh + " --out " + path("x.csv") + " --hand-hz -5");
  EXPECT_NE(bad_rate.code, 0);
  const CliRun bad_units = run("sim --bvh " + bvh + " --out " + path("x.csv") + " --units furlong");
  EXPECT_NE(bad_units.code, 0);
  EXPECT_NE(bad_units.output.find("--units 'furlong'"), std::string::npos);
}

// Numbers from the command line are whole, finite and in range: NaN passed CLI11's own range
// checks (a NaN clock offset made every timestamp INT64_MIN), as did a zero rate (a hang).
TEST_F(CliTest, NumberOptionsRefuseNanAndOutOfRangeValues) {
  const std::string bvh = write("walk.bvh", testing::make_source_bvh(make_demo_motion(1.0, 30.0), testing::lafan1_spec()));
  for (const char* bad : {"--clock-offset-ms nan 0 0", "--clock-offset-ms 1e300 0 0", "--head-hz nan",
                                "--head-hz 72abc", "--jitter-ms inf"}) {
    const CliRun r = run("sim --bvh " + bvh + " --out " + path("x.csv") + " " + bad);
    EXPECT_NE(r.code, 0) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("is not a"), std::string::npos) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(path("x.csv"))) << bad;
  }
  for (const char* rate : {"0", "-30", "1e-300", "nan"}) {
    const CliRun r = run("eval --data " + bvh + " --rate " + rate);
    EXPECT_NE(r.code, 0) << rate << ": " << r.output;
    EXPECT_NE(r.output.find("--rate"), std::string::npos) << rate << ": " << r.output;
  }
}

TEST_F(CliTest, ConvertWritesCanonicalBvhThatReadsBack) {
  const std::string bvh = write("bn.bvh", testing::make_source_bvh(make_demo_motion(2.0, 30.0),
                                                                   testing::bandai_namco_spec()));
  const CliRun r = run("convert --bvh " + bvh + " --out " + path("canon.bvh") + " --rate 60");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("bandai_namco skeleton"), std::string::npos) << r.output;
  const CliRun again = run("convert --bvh " + path("canon.bvh") + " --out " + path("canon2.bvh"));
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("sparsebody skeleton"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("121 frames at 60 fps"), std::string::npos) << again.output;
}

TEST_F(CliTest, DemoRunsWithoutAnyData) {
  const CliRun r = run("demo --out-dir " + path("demo") + " --seconds 3");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("demo/walk_and_reach.bvh")));
  EXPECT_TRUE(fs::exists(path("demo/walk_and_reach_devices.csv")));
  EXPECT_NE(r.output.find("head:"), std::string::npos);
}

}  // namespace
}  // namespace sparsebody
