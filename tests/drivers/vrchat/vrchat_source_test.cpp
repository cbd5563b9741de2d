// The VRChat source end to end over loopback, as VRChat meets it: HOST_INFO over HTTP names
// the OSC port, bundles of the three pose messages (liblo) arrive as samples in our frame,
// bad datagrams are counted, and silence is reported. No timing thresholds: only generous
// deadlines.
#include "drivers/vrchat/vrchat_source.hpp"

#include <gtest/gtest.h>

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/unity_frame.hpp"
#include "drivers/vrchat/mdns_announcer.hpp"
#include "tests/drivers/vmc_input/liblo_encode.hpp"
#include "tests/drivers/vrchat/source_ports.hpp"
#include "tests/support/http_get.hpp"
#include "tests/support/process.hpp"

namespace sparsebody {
namespace {

using namespace std::chrono_literals;
namespace beast = boost::beast;
namespace http = beast::http;

// One frame of VRChat's output: a timetagged bundle of the three poses (Unity's frame).
testing::Bytes vrchat_frame(const std::array<Pose, kDeviceCount>& ours) {
  lo_timetag now;
  lo_timetag_now(&now);
  lo_bundle b = lo_bundle_new(now);
  const char* paths[] = {"/tracking/vrsystem/head/pose", "/tracking/vrsystem/leftwrist/pose",
                         "/tracking/vrsystem/rightwrist/pose"};
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const Pose u = to_unity(ours[d]);
    const Vec3 e = unity_euler_degrees(u.orientation);
    lo_message m = lo_message_new();
    for (const double v : {u.position.x(), u.position.y(), u.position.z(), e.x(), e.y(), e.z()})
      lo_message_add_float(m, static_cast<float>(v));
    lo_bundle_add_message(b, paths[d], m);
  }
  return testing::serialise(b);
}

std::string detail(const DeviceSource& s) {
  return std::string(s.health().detail.data());
}

TEST(VrchatSource, HostInfoNamesThePortThePosesArriveOn) {
  VrchatSourceOptions o;
  o.advertise = false;
  auto made = create_vrchat_source(o);
  ASSERT_TRUE(made) << made.error().message;
  DeviceSource& source = *made.value();
  EXPECT_EQ(source.info().kind, "vrchat");
  const testing::VrchatPorts ports = testing::vrchat_ports(source.info().name);
  ASSERT_NE(ports.http, 0);

  // What VRChat does: read the tree (it must hold /tracking/vrsystem), then HOST_INFO.
  const auto tree = testing::get_json(ports.http, "/");
  EXPECT_EQ(tree["CONTENTS"]["tracking"]["CONTENTS"]["vrsystem"]["CONTENTS"]["rightwrist"]
                ["CONTENTS"]["pose"]["TYPE"],
            "ffffff")
      << tree.dump();
  const auto info = testing::get_json(ports.http, "/?HOST_INFO");
  EXPECT_EQ(info["OSC_IP"], "127.0.0.1");
  ASSERT_EQ(info["OSC_PORT"].get<int>(), ports.osc) << info.dump();
  EXPECT_TRUE(testing::eventually(
      [&] { return detail(source).find("VRChat found us") != std::string::npos; }, 5s))
      << detail(source);

  const std::array<Pose, kDeviceCount> sent = {
      Pose{Vec3(0.1, 1.62, 0.05), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()))},
      Pose{Vec3(0.3, 1.0, 0.2), Quat(Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()))},
      Pose{Vec3(-0.3, 1.1, 0.25), Quat(Eigen::AngleAxisd(-0.7, Vec3(0, 1, 1).normalized()))}};
  testing::UdpSender to(static_cast<std::uint16_t>(info["OSC_PORT"].get<int>()));
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(to.send(vrchat_frame(sent)));
  std::vector<DeviceSample> got;
  ASSERT_TRUE(testing::eventually(
      [&] {
        std::array<DeviceSample, 64> buffer;
        while (const std::size_t n = source.read(monotonic_now(), buffer))
          got.insert(got.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
        return got.size() >= 15;
      },
      10s))
      << got.size() << " samples; " << detail(source);
  for (const DeviceSample& s : got) {
    const Pose& want = sent[index(s.device)];
    EXPECT_LT((s.pose.position - want.position).norm(), 1e-5) << name(s.device);
    EXPECT_LT(s.pose.orientation.angularDistance(want.orientation), 1e-4) << name(s.device);
  }
  // A datagram's samples are handed over before it is counted: wait for the count.
  EXPECT_TRUE(testing::eventually([&] { return source.health().reports == 5; }, 5s));
  EXPECT_EQ(source.health().decode_errors, 0u);
  EXPECT_TRUE(testing::eventually(
      [&] { return detail(source).find("receiving from 127.0.0.1:") != std::string::npos; }, 5s))
      << detail(source);

  // Garbage, an unknown address, a refused pose: counted, never samples.
  ASSERT_TRUE(to.send(testing::bytes_of("not osc at all!!")));
  ASSERT_TRUE(to.send(testing::vmc_pose_packet("/VMC/Ext/Hmd/Pos", "X", {0, 1, 0, 0, 0, 0, 1})));
  lo_message nan = lo_message_new();
  for (const float v : {NAN, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f}) lo_message_add_float(nan, v);
  ASSERT_TRUE(to.send(testing::serialise(nan, "/tracking/vrsystem/head/pose")));
  ASSERT_TRUE(testing::eventually(
      [&] { return source.health().reports == 8 && source.health().decode_errors == 3; }, 5s))
      << source.health().reports << " reports, " << source.health().decode_errors << " errors";
  std::array<DeviceSample, 8> none;
  EXPECT_EQ(source.read(monotonic_now(), none), 0u);
  EXPECT_TRUE(testing::eventually(
      [&] {
        const std::string d = detail(source);
        return d.find("refused 1 (NaN or infinity)") != std::string::npos &&
               d.find("unknown 1") != std::string::npos &&
               d.find("malformed 1") != std::string::npos;
      },
      5s))
      << detail(source);

  // VRChat stops: the detail says so, and for how long.
  EXPECT_TRUE(testing::eventually(
      [&] { return detail(source).find("VRChat silent for") != std::string::npos; }, 5s))
      << detail(source);
}

TEST(VrchatSource, APortInUseIsAnErrorThatSaysWhatToDo) {
  VrchatSourceOptions o;
  o.advertise = false;
  auto first = create_vrchat_source(o);
  ASSERT_TRUE(first) << first.error().message;
  // A plain socket on the port (no SO_REUSEPORT) keeps a second source off it.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  o.osc_port = ntohs(a.sin_port);
  auto second = create_vrchat_source(o);
  ::close(fd);
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("127.0.0.1:" + std::to_string(o.osc_port)),
            std::string::npos)
      << second.error().message;
  EXPECT_NE(second.error().message.find("port = 0"), std::string::npos) << second.error().message;
}

// Announced over mDNS as VRChat browses for it: _oscjson._tcp on the HTTP port and
// _osc._udp on the OSC port at 127.0.0.1 (services on loopback), found by avahi-browse; a
// second service of the same name is renamed. Needs a running avahi-daemon: skipped
// without one, except where SPARSEBODY_REQUIRE_AVAHI is set (scripts/run-tests.sh starts
// one and sets it).
TEST(VrchatSource, AnnouncedOverMdns) {
  const std::string name = "sparsebody-test-" + std::to_string(::getpid());
  auto announcer =
      MdnsAnnouncer::start(name, {{"_oscjson._tcp", 45001}, {"_osc._udp", 45002}}, "127.0.0.1");
  const bool up = testing::eventually([&] { return announcer->announced(); }, 5s);
  if (!up && std::getenv("SPARSEBODY_REQUIRE_AVAHI") == nullptr)
    GTEST_SKIP() << "no avahi-daemon answered here (" << announcer->state()
                 << "); scripts/run-tests.sh starts one";
  ASSERT_TRUE(up) << announcer->state();
  EXPECT_EQ(announcer->state(), "announced as \"" + name + "\"");
  auto twin = MdnsAnnouncer::start(name, {{"_oscjson._tcp", 45003}});
  ASSERT_TRUE(testing::eventually([&] { return twin->announced(); }, 5s)) << twin->state();
  EXPECT_EQ(twin->state(), "announced as \"" + name + " #2\"");
  const auto browse = [&](const char* type) {
    std::string out;
    FILE* p = ::popen(
        (std::string("timeout 10 avahi-browse -rpt ") + type + " 2>/dev/null").c_str(), "r");
    char line[1024];
    while (p != nullptr && std::fgets(line, sizeof line, p) != nullptr) out += line;
    if (p != nullptr) ::pclose(p);
    return out;
  };
  const std::string json = browse("_oscjson._tcp");
  EXPECT_NE(json.find(name), std::string::npos) << json;
  EXPECT_NE(json.find(";127.0.0.1;45001;"), std::string::npos) << json;  // reached on loopback
  const std::string osc = browse("_osc._udp");
  EXPECT_NE(osc.find(";45002;"), std::string::npos) << osc;
}

}  // namespace
}  // namespace sparsebody
