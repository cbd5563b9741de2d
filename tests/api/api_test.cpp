// libsparsebody as a program that links it sees it: only <sparsebody/...> headers and the
// shared library (no stage's own headers are reachable from here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "sparsebody/sparsebody.hpp"
#include "tests/cli/run_cli.hpp"
#include "tests/support/temp_dir.hpp"

namespace api = sparsebody::api;
using sparsebody::testing::run_cli;
using sparsebody::testing::TempDir;

namespace {

double distance(const api::Vec3& a, const api::Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A demo recording (the CLI's procedural walk and reach) and the CLI's own replay of it.
struct Recording {
  TempDir dir;
  std::string log = dir.file("walk_and_reach_devices.csv");
  std::string json = dir.file("ticks.jsonl");
  Recording() {
    const auto demo = run_cli("demo --seconds 6 --out-dir " + dir.path().string());
    EXPECT_EQ(demo.code, 0) << demo.output;
    const auto replay = run_cli("replay --log " + log + " --out-json " + json);
    EXPECT_EQ(replay.code, 0) << replay.output;
  }
};

const api::Model& shipped_model() {
  static const api::Model model = [] {
    auto m = api::Model::load("sparsebody");
    if (!m) ADD_FAILURE() << m.error().message;
    return std::move(m).value();
  }();
  return model;
}

}  // namespace

TEST(Api, VersionIsTheSourceTreesVersionFile) {
  std::string file = read_text(SPARSEBODY_SOURCE_DIR "/VERSION");
  file.erase(file.find_last_not_of(" \n") + 1);
  EXPECT_EQ(std::string(api::version()), file);
  EXPECT_EQ(std::string(SPARSEBODY_VERSION_STRING), file);
  // The shipped weights record the version that exported them (not necessarily this one).
  const std::string& by = shipped_model().info().written_by;
  int major = -1, minor = -1, patch = -1, end = 0;
  EXPECT_EQ(std::sscanf(by.c_str(), "%d.%d.%d%n", &major, &minor, &patch, &end), 3) << by;
  EXPECT_EQ(static_cast<std::size_t>(end), by.size()) << by;
}

TEST(Api, LoadsShippedModelsByNameAndRefusesWhatIsNotOne) {
  const api::ModelInfo& info = shipped_model().info();
  EXPECT_EQ(info.kind, "sparsebody");
  EXPECT_EQ(info.rate_hz, 30.0);
  EXPECT_GT(info.parameters, 100000u);
  auto ik = api::Model::load("ik");
  ASSERT_TRUE(ik) << ik.error().message;
  EXPECT_EQ(ik->info().kind, "ik");

  TempDir dir;
  auto missing = api::Model::load(dir.file("none.safetensors"));
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, api::ErrorCode::model);
  EXPECT_NE(missing.error().message.find("none.safetensors"), std::string::npos);
  // A folder, and a file that is not a model: an Error each, never an exception.
  auto folder = api::Model::load(dir.path().string());
  EXPECT_FALSE(folder);
  std::ofstream(dir.file("junk.safetensors")) << "not a weight file";
  auto junk = api::Model::load(dir.file("junk.safetensors"));
  ASSERT_FALSE(junk);
  EXPECT_EQ(junk.error().code, api::ErrorCode::model);
}

TEST(Api, RefusesSettingsOutOfRangeNamingThem) {
  api::TrackerSettings s;
  s.lost_after_ms = 0.0;
  auto t = api::Tracker::create(shipped_model(), s);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, api::ErrorCode::invalid_argument);
  EXPECT_NE(t.error().message.find("lost_after_ms"), std::string::npos);

  s = {};
  s.skeleton.offsets[api::index(api::Joint::left_knee)].y = std::nan("");
  t = api::Tracker::create(shipped_model(), s);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("left_knee"), std::string::npos);

  s = {};
  for (auto& o : s.skeleton.offsets) o = {o.x * 100, o.y * 100, o.z * 100};  // centimetres
  t = api::Tracker::create(shipped_model(), s);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("metres"), std::string::npos);

  s = {};
  s.max_extrapolation_ms = 5000.0;
  EXPECT_FALSE(api::Tracker::create(shipped_model(), s));
}

TEST(Api, CountsAndRefusesBadSamples) {
  auto t = api::Tracker::create(shipped_model());
  ASSERT_TRUE(t) << t.error().message;
  api::Sample s;
  s.t_ns = 1'000'000;
  s.pose.position = {0.0, 1.6, 0.0};
  EXPECT_EQ(t->push(s), api::PushResult::accepted);
  s.device = static_cast<api::Device>(7);
  EXPECT_EQ(t->push(s), api::PushResult::rejected_device);
  s.device = api::Device::left_hand;
  s.pose.position.x = std::nan("");
  EXPECT_EQ(t->push(s), api::PushResult::rejected_non_finite);
  s.pose.position.x = 0.2;
  s.pose.orientation = {2.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(t->push(s), api::PushResult::rejected_quaternion);
  s.pose.orientation = {1.002, 0.0, 0.0, 0.0};
  EXPECT_EQ(t->push(s), api::PushResult::repaired);
  EXPECT_EQ(t->push(s), api::PushResult::rejected_duplicate);
  const api::TrackerCounts c = t->counts();
  EXPECT_EQ(c.rejected_device, 1u);
  EXPECT_EQ(c.devices[0].accepted, 1u);
  EXPECT_EQ(c.devices[1].accepted, 1u);
  EXPECT_EQ(c.devices[1].repaired, 1u);
  EXPECT_EQ(c.devices[1].rejected, 3u);
  EXPECT_EQ(api::device_name(static_cast<api::Device>(7)), "");
}

// replay() is `sparsebody replay --log`, tick for tick.
TEST(Api, ReplayMatchesTheCommandLinesJsonOutput) {
  Recording rec;
  auto samples = api::read_device_log(rec.log);
  ASSERT_TRUE(samples) << samples.error().message;
  auto r = api::replay(shipped_model(), *samples);
  ASSERT_TRUE(r) << r.error().message;

  std::ifstream in(rec.json);
  std::string line;
  std::size_t n = 0;
  double worst = 0.0;
  while (std::getline(in, line)) {
    ASSERT_LT(n, r->bodies.size());
    const auto j = nlohmann::json::parse(line);
    const api::Body& b = r->bodies[n++];
    EXPECT_EQ(j["t_ns"].get<std::int64_t>(), b.t_ns);
    EXPECT_EQ(j["tick"].get<std::uint64_t>(), b.tick);
    EXPECT_EQ(j["valid"].get<bool>(), b.valid);
    for (std::size_t k = 0; k < api::kJointCount; ++k) {
      const auto& p =
          j["joints"][std::string(api::joint_name(static_cast<api::Joint>(k)))]["position"];
      worst = std::max(worst, distance({p[0], p[1], p[2]}, b.joints[k].position));
    }
  }
  EXPECT_EQ(n, r->bodies.size());
  EXPECT_GT(n, 150u);
  // Equal in the dev and release builds. The sanitizer build compiles the model stage at
  // another optimisation level than the rest, and the linker may pick either copy of an
  // inline function for each binary: the last bit can differ there.
  EXPECT_LT(worst, 1e-12) << "the library and the command line disagree";
  EXPECT_EQ(r->counts.ticks, n);
  // Calibrated on the recording: not the standard skeleton.
  EXPECT_NE(r->skeleton.head_height(), api::Skeleton::standard().head_height());
}

// Streaming through push/poll gives the replay's ticks (the replay only adds the offline
// rule's end: it stops at the last tick every device covers).
TEST(Api, StreamingGivesTheReplaysBodies) {
  Recording rec;
  auto samples = api::read_device_log(rec.log);
  ASSERT_TRUE(samples);
  api::ReplayOptions o;
  o.calibrate = false;
  auto r = api::replay(shipped_model(), *samples, o);
  ASSERT_TRUE(r) << r.error().message;

  auto t = api::Tracker::create(shipped_model());
  ASSERT_TRUE(t);
  EXPECT_EQ(t->rate_hz(), 30.0);
  std::vector<api::Body> streamed;
  api::Body body;
  for (const api::Sample& s : *samples) {
    ASSERT_TRUE(api::is_accepted(t->push(s)));
    while (t->poll(s.t_ns, body)) streamed.push_back(body);
  }
  ASSERT_GE(streamed.size(), r->bodies.size() - 1);
  for (std::size_t i = 0; i < r->bodies.size() && i < streamed.size(); ++i) {
    ASSERT_EQ(streamed[i].t_ns, r->bodies[i].t_ns);
    for (std::size_t k = 0; k < api::kJointCount; ++k)
      ASSERT_EQ(distance(streamed[i].joints[k].position, r->bodies[i].joints[k].position), 0.0)
          << "tick " << i << " joint " << api::joint_name(static_cast<api::Joint>(k));
  }
  const api::Body& last = streamed.back();
  EXPECT_TRUE(last.valid);
  EXPECT_LT(distance(last.joints[api::index(api::Joint::head)].position,
                     last.devices[api::index(api::Device::head)].position),
            0.2);
}

// No global state: trackers on several threads, sharing one model, each give what one
// tracker alone gives.
TEST(Api, SeveralTrackersOnSeveralThreads) {
  Recording rec;
  auto samples = api::read_device_log(rec.log);
  ASSERT_TRUE(samples);
  const auto run = [&](std::vector<api::Body>& out) {
    auto t = api::Tracker::create(shipped_model());
    if (!t) return;
    api::Body body;
    for (const api::Sample& s : *samples) {
      t->push(s);
      while (t->poll(s.t_ns, body)) out.push_back(body);
    }
  };
  std::vector<api::Body> alone;
  run(alone);
  std::vector<api::Body> a, b, c;
  std::thread ta(run, std::ref(a)), tb(run, std::ref(b)), tc(run, std::ref(c));
  ta.join();
  tb.join();
  tc.join();
  ASSERT_GT(alone.size(), 100u);
  for (const auto* other : {&a, &b, &c}) {
    ASSERT_EQ(other->size(), alone.size());
    for (std::size_t i = 0; i < alone.size(); ++i)
      ASSERT_EQ(distance((*other)[i].joints[0].position, alone[i].joints[0].position), 0.0);
  }
}

TEST(Api, CalibratesFromWhatItSaw) {
  Recording rec;
  auto samples = api::read_device_log(rec.log);
  ASSERT_TRUE(samples);
  auto t = api::Tracker::create(shipped_model());
  ASSERT_TRUE(t);
  auto early = t->calibrate();
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().code, api::ErrorCode::calibration);
  api::Body body;
  for (const api::Sample& s : *samples) {
    t->push(s);
    while (t->poll(s.t_ns, body)) {
    }
  }
  auto c = t->calibrate();
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(t->skeleton().head_height(), c->head_height());
  auto r = api::replay(shipped_model(), *samples);  // calibrated on the whole recording
  ASSERT_TRUE(r);
  EXPECT_NEAR(c->head_height(), r->skeleton.head_height(), 0.01);
}

TEST(Api, DeviceLogErrorsNameFileAndLineAndRoundTrip) {
  auto bad = api::parse_device_log(
      "t_ns,device,px,py,pz,qw,qx,qy,qz\n1,head,0,1.6,0,1,0,0,0\n2,elbow,0,1,0,1,0,0,0\n",
      "mine.csv");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, api::ErrorCode::device_log);
  EXPECT_NE(bad.error().message.find("mine.csv"), std::string::npos);
  EXPECT_NE(bad.error().message.find('3'), std::string::npos) << bad.error().message;

  TempDir dir;
  std::vector<api::Sample> samples(2);
  samples[1].t_ns = 11'111'111;
  samples[1].device = api::Device::right_hand;
  samples[1].pose = {{0.1234567890123, 1.0, -0.5}, {0.6, 0.8, 0.0, 0.0}};
  ASSERT_TRUE(api::write_device_log(dir.file("x.csv"), samples));
  auto back = api::read_device_log(dir.file("x.csv"));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1].device, api::Device::right_hand);
  EXPECT_EQ((*back)[1].pose.position.x, 0.1234567890123);
  EXPECT_EQ((*back)[1].pose.orientation.x, 0.8);
  samples[0].device = static_cast<api::Device>(9);
  EXPECT_FALSE(api::write_device_log(dir.file("y.csv"), samples));
}

TEST(Api, NamesAndHierarchy) {
  EXPECT_EQ(api::joint_name(api::Joint::left_foot), "left_foot");
  EXPECT_EQ(api::joint_from_name("right_wrist"), api::Joint::right_wrist);
  EXPECT_FALSE(api::joint_from_name("tail"));
  EXPECT_EQ(api::joint_parent(api::Joint::pelvis), -1);
  EXPECT_EQ(api::joint_parent(api::Joint::left_knee), static_cast<int>(api::Joint::left_hip));
  EXPECT_EQ(api::device_from_name("left_hand"), api::Device::left_hand);
  const api::Skeleton tall = api::Skeleton::standard().scaled_to_head_height(1.7);
  EXPECT_NEAR(tall.head_height(), 1.7, 1e-9);
}

TEST(ApiDeathTest, ValueOfAnErrorStopsTheProgram) {
  auto missing = api::Model::load("/nonexistent.safetensors");
  EXPECT_DEATH((void)missing.value(), "");
}
