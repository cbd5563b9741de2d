// sparsebodyd with VRChat on both sides, the real binary against a test peer that plays
// VRChat: it finds the daemon's OSCQuery service (over mDNS when an avahi-daemon runs, else
// from the status), reads HOST_INFO for the OSC port, streams the head and wrists of a
// device log there as VRChat does (a timetagged bundle a frame, Unity's frame, Euler
// degrees), and receives the trackers with liblo's oscdump. The trackers must be the
// daemon's own estimate (its JSON recorder) after the frame conversion, and stop when the
// peer stops.
#include <gtest/gtest.h>
#include <lo/lo.h>

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/unity_frame.hpp"
#include "publish/vrchat_publisher.hpp"
#include "tests/daemon/daemon_harness.hpp"
#include "tests/drivers/vrchat/source_ports.hpp"
#include "tests/support/http_get.hpp"

namespace sparsebody {
namespace {

using namespace daemon_test;
namespace beast = boost::beast;
namespace http = beast::http;

// The ports of the OSCQuery services mDNS announces as "sparsebody" (or avahi's "sparsebody
// #2" ...) at 127.0.0.1; empty when no avahi-daemon answers here.
std::vector<std::uint16_t> browse_oscquery_ports() {
  FILE* p = ::popen("timeout 10 avahi-browse -rpt _oscjson._tcp 2>/dev/null", "r");
  if (p == nullptr) return {};
  char line[1024];
  std::vector<std::uint16_t> ports;
  // "=;lo;IPv4;sparsebody;_oscjson._tcp;local;host-sparsebody.local;127.0.0.1;PORT;..."
  while (std::fgets(line, sizeof line, p) != nullptr) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ';');) f.push_back(field);
    const bool ours =
        f.size() > 8 && (f[3] == "sparsebody" || f[3].rfind("sparsebody\\032#", 0) == 0);
    if (ours && f[0] == "=" && f[2] == "IPv4" && f[4] == "_oscjson._tcp" && f[7] == "127.0.0.1")
      ports.push_back(static_cast<std::uint16_t>(std::stoi(f[8])));
  }
  ::pclose(p);
  return ports;
}

// VRChat's side: a bundle a headset sample with the newest of each wrist, paced in real time.
void send_like_vrchat(std::uint16_t port, const std::vector<DeviceSample>& samples) {
  lo_address to = lo_address_new("127.0.0.1", std::to_string(port).c_str());
  std::array<std::optional<Pose>, kDeviceCount> newest;
  const auto start = std::chrono::steady_clock::now();
  const TimeNs t0 = samples.front().t_ns;
  const char* paths[] = {"/tracking/vrsystem/head/pose", "/tracking/vrsystem/leftwrist/pose",
                         "/tracking/vrsystem/rightwrist/pose"};
  for (const DeviceSample& s : samples) {
    newest[index(s.device)] = s.pose;
    if (s.device != DeviceRole::head || !newest[1] || !newest[2]) continue;
    std::this_thread::sleep_until(start + std::chrono::nanoseconds(s.t_ns - t0));
    lo_timetag now;
    lo_timetag_now(&now);
    lo_bundle b = lo_bundle_new(now);
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      const Pose u = to_unity(*newest[d]);
      const Vec3 e = unity_euler_degrees(u.orientation);
      lo_message m = lo_message_new();
      for (const double v : {u.position.x(), u.position.y(), u.position.z(), e.x(), e.y(), e.z()})
        lo_message_add_float(m, static_cast<float>(v));
      lo_bundle_add_message(b, paths[d], m);
    }
    lo_send_bundle(to, b);
    lo_bundle_free_recursive(b);
  }
  lo_address_free(to);
}

struct TrackerTickDump {
  std::map<std::string, Vec3> vectors;  // address -> x y z
};

// One tick of VRChat trackers: from /tracking/trackers/1/position to the next.
std::vector<TrackerTickDump> tracker_ticks(const std::vector<DumpLine>& lines) {
  std::vector<TrackerTickDump> ticks;
  for (const auto& l : lines) {
    if (l.address == "/tracking/trackers/1/position") ticks.emplace_back();
    if (ticks.empty() || l.args.size() != 3) continue;
    ticks.back().vectors[l.address] =
        Vec3(std::stod(l.args[0]), std::stod(l.args[1]), std::stod(l.args[2]));
  }
  return ticks;
}

Vec3 vec3(const nlohmann::json& a) {
  return Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}
Quat quat(const nlohmann::json& a) {
  return Quat(a[0].get<double>(), a[1].get<double>(), a[2].get<double>(), a[3].get<double>());
}

TEST(DaemonVrchat, TrackersComeBackAsTheEstimateAndStopWithVrchat) {
  testing::TempDir dir;
  Dump vrchat(dir.path(), "vrchat");  // VRChat's OSC input (9000 in the game)
  const std::string ticks_path = (dir.path() / "ticks.jsonl").string();
  Daemon daemon(dir, daemon_section(dir) +
                         "[[source]]\nkind = \"vrchat\"\n"
                         "[[publish]]\nkind = \"vrchat\"\nport = " +
                         std::to_string(vrchat.port()) +
                         "\n[[publish]]\nkind = \"json\"\npath = \"" + ticks_path + "\"\n");
  ASSERT_TRUE(daemon.serving()) << read(daemon.log);

  // Find the service as VRChat does: mDNS first, the status where no avahi-daemon runs.
  auto status = status_of(daemon.socket);
  const std::string name = status["sources"][0].value("name", "");
  ASSERT_NE(name.find("OSCQuery http://127.0.0.1:"), std::string::npos) << status.dump(2);
  const std::uint16_t http_port = testing::vrchat_ports(name).http;
  ASSERT_NE(http_port, 0) << name;
  if (const auto announced = browse_oscquery_ports(); !announced.empty())
    EXPECT_NE(std::find(announced.begin(), announced.end(), http_port), announced.end())
        << "mDNS does not announce the port the status names at 127.0.0.1";
  else if (std::getenv("SPARSEBODY_REQUIRE_AVAHI") != nullptr)
    ADD_FAILURE() << "no avahi-daemon answered, and SPARSEBODY_REQUIRE_AVAHI is set";
  else
    std::cout << "no avahi-daemon answered: the OSCQuery port is taken from the status\n";
  const auto tree = testing::get_json(http_port, "/tracking/vrsystem");
  ASSERT_EQ(tree["FULL_PATH"], "/tracking/vrsystem") << tree.dump();
  const auto info = testing::get_json(http_port, "/?HOST_INFO");
  const auto osc_port = static_cast<std::uint16_t>(info["OSC_PORT"].get<int>());
  ASSERT_NE(osc_port, 0) << info.dump();

  SimulatorSettings sim = default_simulator_settings();
  send_like_vrchat(osc_port, simulate_devices(make_demo_motion(4.0, 60.0), sim));

  // VRChat stops: the status says so and the trackers stop, rather than freeze mid-air.
  ASSERT_TRUE(testing::eventually(
      [&] {
        const auto s = status_of(daemon.socket);
        return s.is_object() &&
               s["sources"][0].value("detail", "").find("VRChat silent for") != std::string::npos &&
               s.value("silent_ticks", 0) > 0;
      },
      5s))
      << status_of(daemon.socket).dump(2);
  const std::size_t before = tracker_ticks(vrchat.lines()).size();
  std::this_thread::sleep_for(500ms);
  const auto ticks = tracker_ticks(vrchat.lines());
  EXPECT_EQ(ticks.size(), before) << "trackers still arrive after VRChat stopped";
  ASSERT_GT(ticks.size(), 60u);
  expect_sigterm_stops_within_a_second(daemon);

  // Every tick sent is the tick the daemon estimated (its JSON recorder saw the same ticks),
  // in VRChat's frame: hips and feet to a millimetre, every tracker's rotation too.
  std::vector<nlohmann::json> estimated;
  std::istringstream lines(read(ticks_path));
  // Only ticks with every device tracked go to VRChat.
  for (std::string line; std::getline(lines, line);) {
    auto tick = nlohmann::json::parse(line);
    if (tick["valid"].get<bool>()) estimated.push_back(std::move(tick));
  }
  ASSERT_EQ(estimated.size(), ticks.size());
  const std::vector<Joint> trackers = default_vrchat_trackers();
  double worst_mm = 0.0, worst_deg = 0.0;
  for (std::size_t t = 0; t < ticks.size(); ++t) {
    const auto& v = ticks[t].vectors;
    EXPECT_EQ(v.size(), 2 * trackers.size() + 1) << "tick " << t << ": the tracker set";
    for (std::size_t n = 0; n < trackers.size(); ++n) {
      const auto& joint = estimated[t]["joints"][std::string(kJointNames[index(trackers[n])])];
      const std::string base = "/tracking/trackers/" + std::to_string(n + 1);
      ASSERT_TRUE(v.count(base + "/position") && v.count(base + "/rotation")) << base;
      const Vec3 want = to_unity(vec3(joint["position"]));
      if (n < 3)  // pelvis and both ankles
        worst_mm = std::max(worst_mm, 1000.0 * (v.at(base + "/position") - want).norm());
      const Quat got = from_unity(unity_quaternion_from_euler_degrees(v.at(base + "/rotation")));
      worst_deg = std::max(worst_deg, got.angularDistance(quat(joint["rotation"])) * 180.0 / M_PI);
    }
    EXPECT_LT((v.at("/tracking/trackers/head/position") -
               to_unity(vec3(estimated[t]["joints"]["head"]["position"])))
                  .norm(),
              1e-3);
  }
  EXPECT_LT(worst_mm, 1.0);
  EXPECT_LT(worst_deg, 0.01);
  std::cout << ticks.size() << " ticks: hips and feet within " << worst_mm
            << " mm of the estimate, rotations within " << worst_deg << " degrees\n";
}

}  // namespace
}  // namespace sparsebody
