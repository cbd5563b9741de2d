// sparsebodyd end to end: the real binary, a device log replayed in real time, and liblo's
// oscdump (a real OSC receiver) on loopback ports.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <lo/lo.h>
#include <nlohmann/json.hpp>

#include "core/skeleton.hpp"
#include "core/text_file.hpp"
#include "core/unity_frame.hpp"
#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "mocap/demo_motion.hpp"
#include "mocap/motion_loader.hpp"
#include "tests/daemon/daemon_harness.hpp"
#include "tests/support/liberty_capture.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/udp_receiver.hpp"
#include "tests/support/ws_client.hpp"

namespace sparsebody {
namespace {

using namespace daemon_test;

// One tick of VMC messages: from a /VMC/Ext/OK to the next.
std::vector<std::vector<DumpLine>> split_ticks(const std::vector<DumpLine>& lines) {
  std::vector<std::vector<DumpLine>> ticks;
  for (const auto& l : lines) {
    if (l.address == "/VMC/Ext/OK") ticks.emplace_back();
    if (!ticks.empty()) ticks.back().push_back(l);
  }
  return ticks;
}

// The avatar a VMC receiver poses from one tick's bones (FK over the humanoid hierarchy,
// which has our joints' parents), in Unity's frame.
struct AvatarPose {
  std::array<Quat, kJointCount> rotation;
  std::array<Vec3, kJointCount> position;
  bool complete = false;
};

AvatarPose pose_avatar(const std::vector<DumpLine>& tick) {
  static const std::array<std::string, kJointCount> names = {
      "Hips", "LeftUpperLeg", "RightUpperLeg", "Spine", "LeftLowerLeg", "RightLowerLeg",
      "Chest", "LeftFoot", "RightFoot", "UpperChest", "LeftToes", "RightToes", "Neck",
      "LeftShoulder", "RightShoulder", "Head", "LeftUpperArm", "RightUpperArm", "LeftLowerArm",
      "RightLowerArm", "LeftHand", "RightHand"};
  std::map<std::string, std::pair<Vec3, Quat>> bones;
  for (const auto& l : tick)
    if (l.address == "/VMC/Ext/Bone/Pos" && l.args.size() == 8)
      bones[l.args[0]] = {Vec3(std::stod(l.args[1]), std::stod(l.args[2]), std::stod(l.args[3])),
                          Quat(std::stod(l.args[7]), std::stod(l.args[4]), std::stod(l.args[5]),
                               std::stod(l.args[6]))};
  AvatarPose a;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto it = bones.find(names[j]);
    if (it == bones.end()) return a;
    const auto [p, q] = it->second;
    const int parent = kJointParents[j];
    if (parent < 0) {
      a.rotation[j] = q.normalized();
      a.position[j] = p;
    } else {
      const auto pj = static_cast<std::size_t>(parent);
      a.rotation[j] = (a.rotation[pj] * q).normalized();
      a.position[j] = a.position[pj] + a.rotation[pj] * p;
    }
  }
  a.complete = true;
  return a;
}

TEST(Daemon, ReplaysALogToEveryPublisherAndExitsWhenItEnds) {
  testing::TempDir dir;
  const std::string log = demo_log(dir.path(), 3.0);
  Dump vmc(dir.path(), "vmc"), vrchat(dir.path(), "vrchat"), osc(dir.path(), "osc");
  const auto bvh = dir.path() / "body.bvh";
  const std::string config = daemon_section(dir) +
                             "[[source]]\nkind = \"device-log\"\npath = \"" + log +
                             "\"\nloop = false\n"
                             "[[publish]]\nkind = \"vmc\"\nport = " + std::to_string(vmc.port()) + "\n"
                             "[[publish]]\nkind = \"vrchat\"\nport = " + std::to_string(vrchat.port()) + "\n"
                             "[[publish]]\nkind = \"osc\"\nport = " + std::to_string(osc.port()) + "\n"
                             "[[publish]]\nkind = \"bvh\"\npath = \"" + bvh.string() + "\"\n";
  Daemon d(dir, config);
  const auto rc = d.process->wait(20s);
  ASSERT_TRUE(rc.has_value()) << "still running after the 3 s log ended";
  EXPECT_EQ(*rc, 0) << read(d.log);
  EXPECT_NE(read(d.log).find("every source has ended"), std::string::npos) << read(d.log);
  std::this_thread::sleep_for(200ms);

  // VMC: every humanoid bone by its Unity name, plausible local poses.
  const auto v = vmc.lines();
  std::set<std::string> bones;
  std::size_t oks = 0;
  for (const auto& l : v) {
    if (l.address == "/VMC/Ext/OK") ++oks;
    if (l.address != "/VMC/Ext/Bone/Pos") continue;
    ASSERT_EQ(l.types, "sfffffff");
    ASSERT_EQ(l.args.size(), 8u);
    bones.insert(l.args[0]);
    double norm = 0;
    for (int k = 4; k < 8; ++k) norm += std::pow(std::stod(l.args[k]), 2);
    EXPECT_NEAR(norm, 1.0, 1e-3) << l.args[0];
    if (l.args[0] == "Hips") {
      EXPECT_GT(std::stod(l.args[2]), 0.6);  // the pelvis of a standing adult, in metres
      EXPECT_LT(std::stod(l.args[2]), 1.2);
    }
  }
  EXPECT_EQ(bones.size(), 22u);
  for (const char* b : {"Hips", "Spine", "Chest", "UpperChest", "Neck", "Head", "LeftUpperArm",
                        "RightLowerArm", "LeftHand", "RightUpperLeg", "LeftFoot", "RightToes"})
    EXPECT_TRUE(bones.count(b)) << b;
  EXPECT_GT(oks, 60u);  // about 90 ticks in 3 s at 30 Hz, less the start and the end
  EXPECT_LT(oks, 100u);
  // The avatar a receiver would pose from each tick's rotations stands upright: hips up, the
  // neck bone within 20 degrees of vertical, the head facing the way the demo walks (+Z).
  std::size_t posed = 0;
  double facing = 0.0;
  for (const auto& tick : split_ticks(v)) {
    const AvatarPose a = pose_avatar(tick);
    if (!a.complete) continue;
    ++posed;
    // An avatar's neck bone points up its own +Y at rest: where it points now.
    const Vec3 neck = a.rotation[index(Joint::neck)] * Vec3::UnitY();
    EXPECT_GT(neck.y(), std::cos(20.0 / 180.0 * 3.14159265)) << "the head is bent over";
    EXPECT_GT((a.rotation[0] * Vec3::UnitY()).y(), std::cos(30.0 / 180.0 * 3.14159265)) << "the hips lie down";
    facing += (a.rotation[index(Joint::head)] * Vec3::UnitZ()).z();
  }
  EXPECT_GT(posed, 60u);
  EXPECT_GT(facing / static_cast<double>(posed), 0.7);

  // VRChat: the eight default trackers and the head; positions in metres.
  std::set<std::string> addresses;
  for (const auto& l : vrchat.lines()) {
    addresses.insert(l.address);
    ASSERT_EQ(l.types, "fff");
    if (l.address == "/tracking/trackers/1/position") {
      EXPECT_GT(std::stod(l.args[1]), 0.6);
      EXPECT_LT(std::stod(l.args[1]), 1.2);
    }
  }
  EXPECT_EQ(addresses.size(), 17u);
  EXPECT_TRUE(addresses.count("/tracking/trackers/8/rotation"));
  EXPECT_TRUE(addresses.count("/tracking/trackers/head/position"));

  // Plain OSC: a frame message per tick, then every joint.
  std::size_t frames = 0;
  std::set<std::string> joints;
  for (const auto& l : osc.lines()) {
    if (l.address == "/sparsebody/frame") {
      ++frames;
      EXPECT_EQ(l.types, "hhiiiiii");
    } else {
      EXPECT_EQ(l.types, "fffffff");
      joints.insert(l.address);
    }
  }
  EXPECT_EQ(frames, oks);
  EXPECT_EQ(joints.size(), 22u);
  EXPECT_TRUE(joints.count("/sparsebody/joint/left_wrist"));

  // The recording parses back with our importer, one frame per tick.
  auto back = load_canonical_motion(bvh.string());
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back.value().motion.frames.size(), oks);
}

TEST(Daemon, SighupWithABadConfigKeepsRunningAndSigtermStopsWithinASecond) {
  testing::TempDir dir;
  Dump osc(dir.path(), "osc");
  const std::string good = daemon_section(dir) + "[[source]]\nkind = \"demo\"\n[[publish]]\nkind = \"osc\"\nport = " +
                           std::to_string(osc.port()) + "\n";
  Daemon d(dir, good);
  ASSERT_TRUE(d.serving()) << read(d.log);
  write(d.config_path, good + "[[publish]]\nkind = \"vmc\"\nport = 70000\n");
  d.process->signal(SIGHUP);
  ASSERT_TRUE(testing::eventually([&] { return read(d.log).find("reload failed") != std::string::npos; }, 5s))
      << read(d.log);
  EXPECT_NE(read(d.log).find("sparsebodyd.toml:12: publish[2].port: 70000 is out of range"), std::string::npos)
      << read(d.log);
  EXPECT_TRUE(d.process->running());
  const auto before = osc.lines().size();
  std::this_thread::sleep_for(500ms);
  EXPECT_GT(osc.lines().size(), before) << "the old config stopped publishing";
  EXPECT_TRUE(status_of(d.socket).is_object());

  // A good config is taken.
  write(d.config_path, good + "[model]\nname = \"ik\"\n");
  d.process->signal(SIGHUP);
  ASSERT_TRUE(testing::eventually([&] { return read(d.log).find("reloaded") != std::string::npos; }, 10s))
      << read(d.log);
  ASSERT_TRUE(testing::eventually([&] { return status_of(d.socket)["model"].value("kind", "") == "ik"; }, 5s));

  expect_sigterm_stops_within_a_second(d);
  EXPECT_FALSE(std::filesystem::exists(d.socket)) << "the status socket was left behind";
}

TEST(Daemon, SigtermStopsARecordingPlayedAsFastAsPossibleAndCompletesItsFile) {
  testing::TempDir dir;
  const auto bvh = dir.path() / "long.bvh";
  Daemon d(dir, daemon_section(dir) +
                    "[[source]]\nkind = \"demo\"\nseconds = 600\npace = \"as-fast-as-possible\"\n"
                    "[[publish]]\nkind = \"bvh\"\npath = \"" + bvh.string() + "\"\n");
  ASSERT_TRUE(testing::eventually([&] { return std::filesystem::exists(bvh); }, 10s)) << read(d.log);
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(d.process->running()) << "600 s of demo should take longer than this to record";
  expect_sigterm_stops_within_a_second(d);
  auto back = load_canonical_motion(bvh.string());
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_GT(back.value().motion.frames.size(), 0u);
  EXPECT_LT(back.value().motion.frames.size(), 600u * 30u);
}

TEST(Daemon, PublishingToAClosedPortIsLoggedAndSurvived) {
  testing::TempDir dir;
  const std::uint16_t closed = free_udp_port();
  Daemon d(dir, daemon_section(dir) + "[[source]]\nkind = \"demo\"\n[[publish]]\nkind = \"vmc\"\nport = " +
                    std::to_string(closed) + "\n");
  ASSERT_TRUE(d.serving()) << read(d.log);
  ASSERT_TRUE(testing::eventually([&] { return read(d.log).find("Connection refused") != std::string::npos; }, 5s))
      << read(d.log);
  EXPECT_NE(read(d.log).find("nothing listens on that port"), std::string::npos);
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(d.process->running());
  // Rate-limited: one line, not one per datagram.
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = read(d.log).find("not delivered", at)) != std::string::npos; ++at) ++lines;
  EXPECT_EQ(lines, 1u) << read(d.log);
  const auto status = status_of(d.socket);
  EXPECT_GT(status["publishers"][0]["send_failures"].value("refused", 0), 0) << status.dump();
  d.process->signal(SIGTERM);
  EXPECT_EQ(d.process->wait(5s), 0);
}

// What a VR-runtime bridge (Virtual Motion Tracker, a SteamVR-to-VMC sender) does: the
// headset and both controllers as VMC device messages, in Unity's frame, as they move.
void send_like_a_vmc_bridge(std::uint16_t port, const std::vector<DeviceSample>& samples) {
  lo_address to = lo_address_new("127.0.0.1", std::to_string(port).c_str());
  const auto start = std::chrono::steady_clock::now();
  const TimeNs t0 = samples.front().t_ns;
  for (const DeviceSample& s : samples) {
    std::this_thread::sleep_until(start + std::chrono::nanoseconds(s.t_ns - t0));
    const Pose u = to_unity(s.pose);
    const char* address = s.device == DeviceRole::head ? "/VMC/Ext/Hmd/Pos" : "/VMC/Ext/Con/Pos";
    const char* serial = s.device == DeviceRole::head        ? "LHR-HMD"
                         : s.device == DeviceRole::left_hand ? "LHR-CON-A"
                                                             : "LHR-CON-B";
    // liblo reads each 'f' argument as the double C's variadic call promotes it to.
    lo_send(to, address, "sfffffff", serial, u.position.x(), u.position.y(), u.position.z(),
            u.orientation.x(), u.orientation.y(), u.orientation.z(), u.orientation.w());
  }
  lo_address_free(to);
}

TEST(Daemon, TracksTheDevicesAVmcBridgeSendsAndNoticesWhenItStops) {
  testing::TempDir dir;
  const std::uint16_t input = free_udp_port();
  Dump osc(dir.path(), "osc");
  Daemon d(dir, daemon_section(dir) + "[[source]]\nkind = \"vmc\"\nport = " + std::to_string(input) +
                    "\n[[publish]]\nkind = \"osc\"\nport = " + std::to_string(osc.port()) + "\n");
  ASSERT_TRUE(d.serving()) << read(d.log);
  SimulatorSettings sim = default_simulator_settings();
  send_like_a_vmc_bridge(input, simulate_devices(make_demo_motion(3.0, 60.0), sim));

  const auto status = status_of(d.socket);
  ASSERT_TRUE(status.is_object());
  const auto& source = status["sources"][0];
  EXPECT_EQ(source.value("kind", ""), "vmc-input") << status.dump(2);
  EXPECT_EQ(source.value("decode_errors", -1), 0) << status.dump(2);
  // The roles were guessed from one HMD and two controllers: the HMD is the head, and the
  // controller on its left the left hand.
  const std::string detail = source.value("detail", "");
  EXPECT_NE(detail.find("LHR-HMD head"), std::string::npos) << detail;
  EXPECT_NE(detail.find("LHR-CON-A left_hand"), std::string::npos) << detail;
  EXPECT_NE(detail.find("LHR-CON-B right_hand"), std::string::npos) << detail;
  for (const auto& device : status["devices"]) EXPECT_GT(device.value("accepted", 0), 100) << device.dump();
  // The body went out: about 2.5 s of ticks at the model's rate once the window filled.
  std::size_t frames = 0;
  for (const auto& l : osc.lines()) frames += l.address == "/sparsebody/frame";
  EXPECT_GT(frames, 60u);

  // The bridge stops: each device's measured rate falls to zero and the body stops going
  // out (no tick can be complete without its devices).
  ASSERT_TRUE(testing::eventually([&] {
    const auto s = status_of(d.socket);
    if (!s.is_object()) return false;
    for (const auto& device : s["devices"])
      if (device["from"][0].value("rate_hz", -1.0) != 0.0 || device.value("lost_events", 0) == 0) return false;
    return s.value("silent_ticks", 0) > 0;
  }, 5s)) << status_of(d.socket).dump(2);
  std::size_t before = 0;
  for (const auto& l : osc.lines()) before += l.address == "/sparsebody/frame";
  std::this_thread::sleep_for(500ms);
  std::size_t after = 0;
  for (const auto& l : osc.lines()) after += l.address == "/sparsebody/frame";
  EXPECT_EQ(after, before);

  // A reload builds the next session, whose source listens on the same port, before the
  // running one stops; then the bridge comes back and the body goes out again.
  d.process->signal(SIGHUP);
  ASSERT_TRUE(testing::eventually([&] { return read(d.log).find("reloaded") != std::string::npos; }, 10s))
      << read(d.log);
  send_like_a_vmc_bridge(input, simulate_devices(make_demo_motion(2.0, 60.0), sim));
  std::size_t again = 0;
  for (const auto& l : osc.lines()) again += l.address == "/sparsebody/frame";
  EXPECT_GT(again, after + 20) << read(d.log);
  expect_sigterm_stops_within_a_second(d);
}

TEST(Daemon, ReplaysADeviceCaptureAsASourceIntoABvh) {
  testing::TempDir dir;
  SimulatorSettings sim = default_simulator_settings();
  ASSERT_TRUE(testing::write_liberty_capture((dir.path() / "liberty.pcap").string(),
                                             simulate_devices(make_demo_motion(3.0, 60.0), sim)));
  const auto bvh = dir.path() / "body.bvh";
  Daemon d(dir, daemon_section(dir) +
                    "[[source]]\nkind = \"capture\"\ndriver = \"polhemus\"\npath = \"liberty.pcap\"\n"
                    "pace = \"as-fast-as-possible\"\n[[publish]]\nkind = \"bvh\"\npath = \"body.bvh\"\n");
  ASSERT_EQ(d.process->wait(30s), 0) << read(d.log);
  const auto loaded = load_canonical_motion(bvh.string());
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_GT(loaded.value().motion.frames.size(), 60u);  // 3 s at the model's 30 Hz, less its warm-up

  // A capture that is not there stops the start with the config line that names it.
  Daemon missing(dir, daemon_section(dir) +
                            "[[source]]\nkind = \"capture\"\ndriver = \"hydra\"\npath = \"missing.pcap\"\n");
  const auto rc = missing.process->wait(10s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_NE(*rc, 0);
  EXPECT_NE(read(missing.log).find("sparsebodyd.toml:5: source: " + (dir.path() / "missing.pcap").string()),
            std::string::npos)
      << read(missing.log);
}

TEST(Daemon, CheckConfigPrintsEveryMistakeOnALineOfItsOwn) {
  testing::TempDir dir;
  const auto bad = dir.path() / "bad.toml";
  write(bad,
        "[model]\nname = \"sparsbody\"\n"        // 2: unknown model
        "[[source]]\nkind = \"webcam\"\n"        // 4: unknown kind
        "[[source]]\nkind = \"hydra\"\nroles = { middle = \"head\" }\n"  // 7: no such wand
        "[[publish]]\nkind = \"vmc\"\nport = \"x\"\n"  // 10: wrong type
        "[[publish]]\nkind = \"vrchat\"\ntrackers = [\"hips\"]\n"  // 13: unknown joint
        "[[publish]]\nkind = \"osc\"\ncolour = 1\n");  // 16: unknown key
  Process p({kDaemon, "--check-config", bad.string()}, (dir.path() / "out").string(),
            (dir.path() / "err").string());
  EXPECT_EQ(p.wait(10s), 2);
  const std::string err = read(dir.path() / "err");
  std::istringstream in(err);
  std::string line;
  std::vector<int> at;
  while (std::getline(in, line)) {
    ASSERT_EQ(line.rfind(bad.string() + ":", 0), 0u) << line;
    at.push_back(std::stoi(line.substr(bad.string().size() + 1)));
  }
  EXPECT_EQ(at, (std::vector<int>{2, 4, 7, 10, 13, 16})) << err;

  const auto good = dir.path() / "good.toml";
  write(good, "[[source]]\nkind = \"demo\"\n");
  Process ok({kDaemon, "--check-config", good.string()}, (dir.path() / "out2").string(),
             (dir.path() / "err2").string());
  EXPECT_EQ(ok.wait(10s), 0);
  EXPECT_NE(read(dir.path() / "out2").find("valid"), std::string::npos);
}

TEST(Daemon, AMissingSourceFileStopsTheStartWithItsLine) {
  testing::TempDir dir;
  Daemon d(dir, daemon_section(dir) + "[[source]]\nkind = \"device-log\"\npath = \"missing.csv\"\n");
  EXPECT_EQ(d.process->wait(10s), 1);
  EXPECT_NE(read(d.log).find("sparsebodyd.toml:5: source: "), std::string::npos) << read(d.log);
  EXPECT_NE(read(d.log).find("missing.csv"), std::string::npos) << read(d.log);
}

// The systemd protocol, without systemd: a datagram socket at $NOTIFY_SOCKET.
TEST(Daemon, TellsSystemdItIsReadyAliveReloadingAndStopping) {
  testing::TempDir dir;
  const std::string path = (dir.path() / "notify.sock").string();
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  timeval tv{0, 100000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string heard;
  const auto listen_for = [&](const std::string& what, std::chrono::milliseconds deadline) {
    return testing::eventually(
        [&] {
          char buf[4096];
          const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
          if (n > 0) heard += std::string(buf, static_cast<std::size_t>(n)) + "\n";
          return heard.find(what) != std::string::npos;
        },
        deadline);
  };
  Daemon d(dir, daemon_section(dir) + "[[source]]\nkind = \"demo\"\n",
           {{"NOTIFY_SOCKET", path}, {"WATCHDOG_USEC", "500000"}});
  EXPECT_TRUE(listen_for("READY=1", 10s)) << heard << read(d.log);
  EXPECT_TRUE(listen_for("WATCHDOG=1", 2s)) << heard;
  EXPECT_TRUE(listen_for("STATUS=", 7s)) << heard;
  heard.clear();
  d.process->signal(SIGHUP);
  EXPECT_TRUE(listen_for("RELOADING=1", 5s)) << heard;
  EXPECT_TRUE(listen_for("READY=1", 10s)) << heard;
  d.process->signal(SIGTERM);
  EXPECT_TRUE(listen_for("STOPPING=1", 5s)) << heard;
  EXPECT_EQ(d.process->wait(5s), 0);
  ::close(fd);
}

TEST(Daemon, CalibratesLiveSavesItAndUsesItAtTheNextStart) {
  testing::TempDir dir;
  const std::string config = daemon_section(dir) + "[[source]]\nkind = \"demo\"\n";
  {
    Daemon d(dir, config);
    ASSERT_TRUE(d.serving()) << read(d.log);
    const auto out = dir.path() / "calibrate.out";
    Process c({kCli, "calibrate", "--live", "--socket", d.socket, "--standing-seconds", "1",
               "--tpose-seconds", "0.5"},
              out.string(), (dir.path() / "calibrate.err").string());
    ASSERT_EQ(c.wait(20s), 0) << read(dir.path() / "calibrate.err") << read(d.log);
    const std::string said = read(out);
    EXPECT_NE(said.find("Stand upright"), std::string::npos) << said;
    EXPECT_NE(said.find("T-pose"), std::string::npos) << said;
    EXPECT_NE(said.find("applied and saved"), std::string::npos) << said;
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "state" / "calibration.toml"));
    const auto status = status_of(d.socket);
    EXPECT_TRUE(status["calibration"].value("calibrated", false)) << status.dump();
    EXPECT_GT(status["calibration"].value("headset_height_m", 0.0), 1.4) << status.dump();
    d.process->signal(SIGTERM);
    EXPECT_EQ(d.process->wait(5s), 0);
  }
  Daemon again(dir, config);
  ASSERT_TRUE(again.serving()) << read(again.log);
  EXPECT_NE(read(again.log).find("calibration.toml"), std::string::npos) << read(again.log);
  again.process->signal(SIGTERM);
  EXPECT_EQ(again.process->wait(5s), 0);
}

TEST(Daemon, StaysUnder64MegabytesResident) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory is not the daemon's";
#endif
  testing::TempDir dir;
  Dump vmc(dir.path(), "vmc");
  Daemon d(dir, daemon_section(dir) + "[[source]]\nkind = \"demo\"\n[[publish]]\nkind = \"vmc\"\nport = " +
                    std::to_string(vmc.port()) + "\n[[publish]]\nkind = \"osc\"\n");
  ASSERT_TRUE(d.serving()) << read(d.log);
  std::this_thread::sleep_for(2s);
  const std::string status = read("/proc/" + std::to_string(d.process->pid()) + "/status");
  const auto at = status.find("VmHWM:");
  ASSERT_NE(at, std::string::npos);
  const long kb = std::stol(status.substr(at + 6));
  RecordProperty("peak_resident_kb", static_cast<int>(kb));
  std::cout << "sparsebodyd peak resident memory: " << static_cast<double>(kb) / 1024.0 << " MB\n";
  EXPECT_LT(kb, 64 * 1024);
  d.process->signal(SIGTERM);
  EXPECT_EQ(d.process->wait(5s), 0);
}

}  // namespace
}  // namespace sparsebody

namespace sparsebody {
namespace {

using namespace daemon_test;

// The viewer's port, from the line the daemon logs ("web viewer on http://127.0.0.1:N/").
std::uint16_t viewer_port(const Daemon& d) {
  const std::string log = read(d.log);
  const auto at = log.find("web viewer on http://127.0.0.1:");
  if (at == std::string::npos) return 0;
  return static_cast<std::uint16_t>(std::stoi(log.substr(at + 31)));
}

TEST(Daemon, TheWebViewerStreamsTicksAcrossAReload) {
  testing::TempDir dir;
  const std::string config = daemon_section(dir) + "[[source]]\nkind = \"demo\"\n";
  Daemon d(dir, config);
  ASSERT_TRUE(d.serving()) << read(d.log);
  const std::uint16_t port = viewer_port(d);
  ASSERT_NE(port, 0) << read(d.log);
  testing::WsClient page(port, "http://127.0.0.1:" + std::to_string(port));
  ASSERT_EQ(page.handshake(), "");
  const auto hello = page.read_type("hello");
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["mode"], "daemon");
  EXPECT_EQ((*hello)["can_calibrate"], true);
  EXPECT_EQ((*hello)["rate_hz"], 30.0);
  const auto tick = page.read_type("tick");
  ASSERT_TRUE(tick);
  EXPECT_GT((*tick)["joints"][15 * 3 + 1].get<double>(), 1.0);  // the head, up high
  EXPECT_FALSE((*tick)["latency_ms"].is_null());
  const auto status = page.read_type("status");
  ASSERT_TRUE(status);
  EXPECT_NE((*status)["text"].get<std::string>().find("viewer:      http://127.0.0.1:"), std::string::npos)
      << (*status)["text"];

  // A reload: the page keeps its socket, and the next session's ticks arrive on it (its
  // tick numbers start again from 0).
  std::uint64_t before = 0;
  for (int i = 0; i < 30; ++i) {
    const auto t = page.read_type("tick");
    ASSERT_TRUE(t);
    before = (*t)["index"].get<std::uint64_t>();
  }
  ASSERT_GT(before, 30u);
  write(d.config_path, config + "[model]\nname = \"ik\"\n");
  d.process->signal(SIGHUP);
  ASSERT_TRUE(testing::eventually([&] { return read(d.log).find("reloaded") != std::string::npos; }, 10s))
      << read(d.log);
  bool new_stream = false;
  for (int i = 0; i < 600 && !new_stream; ++i) {
    const auto t = page.read_type("tick");
    ASSERT_TRUE(t) << i;
    new_stream = (*t)["index"].get<std::uint64_t>() < before;
  }
  EXPECT_TRUE(new_stream) << "no tick of the new session reached the page";
  const auto after = status_of(d.socket);
  EXPECT_EQ(after["model"].value("name", ""), "ik");
  EXPECT_EQ(after["viewer"].value("browsers", 0), 1) << after.dump();
  bool view_published = false;
  for (const auto& p : after["publishers"])
    view_published = view_published || (p.value("kind", "") == "view" && p.value("ticks", 0) > 0);
  EXPECT_TRUE(view_published) << after.dump();

  // A second daemon on the same port: its viewer is off, said why, and the daemon runs.
  testing::TempDir dir3;
  Daemon taken(dir3, "[daemon]\nstatus_socket = \"" + (dir3.path() / "status.sock").string() +
                         "\"\n[viewer]\nport = " + std::to_string(port) + "\n[[source]]\nkind = \"demo\"\n");
  ASSERT_TRUE(taken.serving()) << read(taken.log);
  EXPECT_NE(read(taken.log).find("web viewer off: cannot listen for the web viewer on 127.0.0.1:" +
                                 std::to_string(port)),
            std::string::npos)
      << read(taken.log);
  const auto off = status_of(taken.socket);
  EXPECT_FALSE(off["viewer"].value("enabled", true)) << off.dump();
  taken.process->signal(SIGTERM);
  EXPECT_EQ(taken.process->wait(5s), 0);
  d.process->signal(SIGTERM);
  EXPECT_EQ(d.process->wait(5s), 0);
}

}  // namespace
}  // namespace sparsebody
