// The whole source against a fake Liberty HS behind the transport interface: setup,
// streaming into the world frame, an unplug, and the unit coming back.
#include "drivers/polhemus/polhemus_source.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "tests/drivers/polhemus/polhemus_wire_builders.hpp"

namespace sparsebody {
namespace {

using testing::Bytes;
using testing::WirePose;

const std::array<WirePose, 3> kPoses{{
    {60.f, 5.f, -10.f, 0.f, 0.f, 0.f, 1.f},  // turned round to face the user's way
    {45.f, -20.f, 25.f, 0.92387953f, 0.f, 0.38268343f, 0.f},
    {45.f, 20.f, 25.f, 0.92387953f, 0.38268343f, 0.f, 0.f},
}};

// What the unit does, shared by every transport the factory hands out: the test plugs
// and unplugs it; each transport dies with the "cable" it was opened on. A Liberty HS, or
// a Viper.
class FakeUnit {
 public:
  explicit FakeUnit(polhemus::Model model = polhemus::Model::liberty_hs) : model_(model) {}
  Result<std::unique_ptr<UsbBulkTransport>> open();
  polhemus::Model model() const { return model_; }

  void unplug() {
    const std::lock_guard lock(m_);
    plugged_ = false;
    ++cable_;
    continuous_ = false;
    pending_.clear();
  }
  void plug() {
    const std::lock_guard lock(m_);
    plugged_ = true;
  }
  std::vector<std::string> commands() const {
    const std::lock_guard lock(m_);
    return commands_;
  }

  // Transport side.
  UsbIo write(int cable, std::span<const std::uint8_t> bytes) {
    const std::lock_guard lock(m_);
    if (cable != cable_) return {UsbIoStatus::gone, 0};
    if (model_ == polhemus::Model::viper) return viper_write(bytes);
    const std::string c(bytes.begin(), bytes.end());
    commands_.push_back(c);
    if (c == "P") {
      continuous_ = false;
      // A single record, as P does: stale by the time setup reads it, so it is drained.
      testing::append_to(pending_, testing::liberty_record(1, frame_, kPoses[0], "LY", 'P'));
    } else if (c ==
               "\x15"
               "0\r") {
      testing::append_to(pending_, testing::active_stations_record(0x0007, 0x0007, 0));
    } else if (c == "C\r") {
      continuous_ = binary_ && metric_ && output_list_;
    } else if (c == "F1\r") {
      binary_ = true;
    } else if (c == "U1\r") {
      metric_ = true;
    } else if (c == "O*,8,9,11,3,7\r") {
      output_list_ = true;
    }
    return {UsbIoStatus::ok, bytes.size()};
  }

  UsbIo read(int cable, std::span<std::uint8_t> into, int timeout_ms) {
    bool streaming = false;
    {
      const std::lock_guard lock(m_);
      if (cable != cable_) return {UsbIoStatus::gone, 0};
      streaming = pending_.empty() && continuous_;
    }
    // About 1 kHz: the unit's pace, not the CPU's.
    if (streaming) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    {
      const std::lock_guard lock(m_);
      if (cable != cable_) return {UsbIoStatus::gone, 0};
      if (pending_.empty() && continuous_) {
        // One frame: the three stations back to back, as one bulk transfer.
        ++frame_;
        if (model_ == polhemus::Model::viper) {
          std::vector<testing::ViperSensor> sensors(3);
          for (std::uint32_t i = 0; i < 3; ++i) {
            const WirePose& w = kPoses[i];
            sensors[i] = {i,    w.x_cm / 100.f, w.y_cm / 100.f, w.z_cm / 100.f,
                          w.qw, w.qx,           w.qy,           w.qz};
          }
          testing::append_to(pending_, testing::viper_pno_frame(frame_, sensors));
        } else {
          for (std::uint8_t s = 1; s <= 3; ++s)
            testing::append_to(pending_, testing::liberty_record(s, frame_, kPoses[s - 1u]));
        }
      }
      if (!pending_.empty()) {
        const std::size_t n = std::min(into.size(), pending_.size());
        std::copy_n(pending_.begin(), n, into.begin());
        pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
        return {UsbIoStatus::ok, n};
      }
    }
    // Nothing to say: a real read blocks for its timeout (shortened: the test need not wait).
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 2)));
    return {UsbIoStatus::timeout, 0};
  }

 private:
  // Commands as "viper <cmd> <action>"; each answered as a Viper does.
  UsbIo viper_write(std::span<const std::uint8_t> bytes) {
    if (bytes.size() < 32 || !polhemus::viper_crc_ok(bytes)) return {UsbIoStatus::ok, bytes.size()};
    const std::uint32_t cmd = bytes[12], action = bytes[16];
    commands_.push_back("viper " + std::to_string(cmd) + " " + std::to_string(action));
    constexpr std::uint32_t kAck = 3;
    switch (cmd) {
      case 7:  // UNITS: metres and quaternions only
        if (action == 0 && bytes[28] == 3 && bytes[32] == 2) {
          units_ = true;
          testing::append_to(pending_, testing::viper_reply(cmd, kAck));
        } else {
          testing::append_to(pending_, testing::viper_reply(cmd, 4));
        }
        break;
      case 0:  // HEMISPHERE
        testing::append_to(pending_, testing::viper_reply(cmd, kAck));
        break;
      case 10:  // STATION_MAP: sensors 0, 1, 2
        testing::append_to(pending_, testing::viper_reply(cmd, kAck, {0x07, 0, 0, 0x01}));
        break;
      case 19:  // CONTINUOUS_PNO
        if (action == 0) {
          continuous_ = units_;
          testing::append_to(pending_, testing::viper_reply(cmd, kAck));
        } else {
          continuous_ = false;
        }
        break;
      default:
        testing::append_to(pending_, testing::viper_reply(cmd, 4));
    }
    return {UsbIoStatus::ok, bytes.size()};
  }

  polhemus::Model model_;
  bool units_ = false;
  mutable std::mutex m_;
  bool plugged_ = true;
  int cable_ = 0;
  bool binary_ = false, metric_ = false, output_list_ = false, continuous_ = false;
  std::uint32_t frame_ = 0;
  std::deque<std::uint8_t> pending_;
  std::vector<std::string> commands_;
};

class FakeTransport final : public UsbBulkTransport {
 public:
  FakeTransport(FakeUnit& unit, int cable) : unit_(unit), cable_(cable) {
    const polhemus::ModelInfo& m = polhemus::model_info(unit.model());
    id_.model = m.model;
    id_.pid = m.pid;
    id_.serial = "L0042";
    id_.bus = 3;
    id_.address = 7;
    id_.endpoint_out = m.endpoint_out;
    id_.endpoint_in = m.endpoint_in;
  }
  UsbIo write(std::span<const std::uint8_t> bytes) override { return unit_.write(cable_, bytes); }
  UsbIo read(std::span<std::uint8_t> into, int timeout_ms) override {
    return unit_.read(cable_, into, timeout_ms);
  }
  const UsbDeviceIdentity& identity() const override { return id_; }

 private:
  FakeUnit& unit_;
  int cable_;
  UsbDeviceIdentity id_;
};

Result<std::unique_ptr<UsbBulkTransport>> FakeUnit::open() {
  const std::lock_guard lock(m_);
  if (!plugged_) return Error{"no Polhemus tracker is plugged in"};
  // A fresh power-up state for the new connection, as a replugged unit has.
  binary_ = metric_ = output_list_ = continuous_ = units_ = false;
  return std::unique_ptr<UsbBulkTransport>(new FakeTransport(*this, cable_));
}

template <class Done>
bool eventually(Done done) {
  // Generous: this waits for an event, it does not time anything.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

PolhemusOptions fast_options() {
  PolhemusOptions o;
  o.command_settle_ms = 1;
  o.reply_timeout_ms = 2000;
  o.live.pump_timeout_ms = 10;
  o.live.retry_first_s = 0.01;
  o.live.retry_max_s = 0.05;
  return o;
}

TEST(PolhemusDefaultBase, DeskMountFacingTheUser) {
  const BaseFrame f = default_polhemus_base_frame();
  // The source's +X (towards the user) is world -Z; its Z (down) is world -Y.
  EXPECT_TRUE((f.base.orientation * Vec3::UnitX()).isApprox(-Vec3::UnitZ(), 1e-12));
  EXPECT_TRUE((f.base.orientation * Vec3::UnitZ()).isApprox(-Vec3::UnitY(), 1e-12));
  EXPECT_TRUE((f.base.orientation * Vec3::UnitY()).isApprox(Vec3::UnitX(), 1e-12));
  // A sensor 60 cm towards the user and 10 cm above the source is in front of the desk.
  Pose p;
  p.position = Vec3(0.6, 0.0, -0.1);
  const Pose w = f.to_world(DeviceRole::head, p);
  EXPECT_TRUE(w.position.isApprox(Vec3(0.0, 0.85, -0.6), 1e-12));
  // A sensor worn looking away from the source (X along the user's gaze, Z down: yawed
  // 180 degrees in the source's frame) gives the device axes product.md expects.
  p.orientation = Quat(0, 0, 0, 1);
  const Quat q = f.to_world(DeviceRole::head, p).orientation;
  EXPECT_TRUE((q * Vec3::UnitZ()).isApprox(Vec3::UnitZ(), 1e-12));  // forward
  EXPECT_TRUE((q * Vec3::UnitY()).isApprox(Vec3::UnitY(), 1e-12));  // up
}

TEST(PolhemusSource, StreamsLosesAndReconnects) {
  FakeUnit unit;
  const PolhemusOptions options = fast_options();
  std::unique_ptr<DeviceSource> source =
      create_polhemus_source(options, [&] { return unit.open(); });
  EXPECT_EQ(source->info().kind, "polhemus");
  EXPECT_TRUE(source->info().roles[index(DeviceRole::head)]);

  std::vector<DeviceSample> got;
  std::array<DeviceSample, 64> buf;
  const auto drain = [&] {
    const std::size_t n = source->read(monotonic_now(), buf);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  };
  ASSERT_TRUE(eventually([&] {
    drain();
    return got.size() >= 30;
  }));

  // The setup sequence, in order, before any sample.
  const std::vector<std::string> cmds = unit.commands();
  const std::vector<std::string> want{"F1\r",
                                      "P",
                                      "\x15"
                                      "0\r",
                                      "U1\r",
                                      "O*,8,9,11,3,7\r",
                                      "H*,1,0,0\r",
                                      "C\r"};
  ASSERT_GE(cmds.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(cmds.begin(), cmds.begin() + 7), want);

  // Every sample in the world frame: the default desk mount applied to the fake's poses.
  const BaseFrame base = default_polhemus_base_frame();
  for (const DeviceSample& s : got) {
    const WirePose& w = kPoses[index(s.device)];
    Pose in_base;
    in_base.position = Vec3(static_cast<double>(w.x_cm), static_cast<double>(w.y_cm), static_cast<double>(w.z_cm)) * 0.01;
    in_base.orientation = Quat(static_cast<double>(w.qw), static_cast<double>(w.qx), static_cast<double>(w.qy), static_cast<double>(w.qz)).normalized();
    const Pose want_pose = base.to_world(s.device, in_base);
    ASSERT_TRUE(s.pose.position.isApprox(want_pose.position, 1e-6)) << s.pose.position.transpose();
    ASSERT_NEAR(std::abs(s.pose.orientation.dot(want_pose.orientation)), 1.0, 1e-6);
  }
  // The head sensor, 60 cm towards the user, 10 cm above the source: in front of the desk,
  // 0.85 m up, facing forward.
  const auto head = std::find_if(
      got.begin(), got.end(), [](const DeviceSample& s) { return s.device == DeviceRole::head; });
  ASSERT_NE(head, got.end());
  EXPECT_TRUE(head->pose.position.isApprox(Vec3(0.05, 0.85, -0.6), 1e-6))
      << head->pose.position.transpose();
  EXPECT_TRUE((head->pose.orientation * Vec3::UnitZ()).isApprox(Vec3::UnitZ(), 1e-6));

  SourceHealth h = source->health();
  EXPECT_EQ(h.link, LinkState::streaming);
  EXPECT_EQ(h.connects, 1u);
  const std::string detail(h.detail.data());
  EXPECT_NE(detail.find("Liberty HS"), std::string::npos) << detail;
  EXPECT_NE(detail.find("L0042"), std::string::npos) << detail;
  EXPECT_NE(detail.find("stations 1,2,3"), std::string::npos) << detail;
  EXPECT_EQ(h.decode_errors, 0u);
  for (const RoleHealth& r : h.roles) EXPECT_GT(r.samples, 0u);

  // Unplugged: the link is lost, and while the unit is away the opener says why.
  unit.unplug();
  ASSERT_TRUE(eventually([&] { return source->health().link == LinkState::lost; }));
  EXPECT_EQ(source->health().losses, 1u);
  ASSERT_TRUE(eventually([&] {
    return std::string(source->health().detail.data()).find("no Polhemus tracker") !=
           std::string::npos;
  }));

  // Back: set up again and streaming.
  drain();
  got.clear();
  unit.plug();
  ASSERT_TRUE(eventually([&] { return source->health().connects == 2; }));
  ASSERT_TRUE(eventually([&] {
    drain();
    return got.size() >= 30;
  }));
  EXPECT_EQ(source->health().link, LinkState::streaming);
  EXPECT_EQ(source->health().decode_errors, 0u);

  // Destroying the source stops continuous output.
  source.reset();
  EXPECT_EQ(unit.commands().back(), "P");
}

TEST(PolhemusSource, ViperSetupAndStream) {
  FakeUnit unit(polhemus::Model::viper);
  std::unique_ptr<DeviceSource> source =
      create_polhemus_source(fast_options(), [&] { return unit.open(); });
  std::vector<DeviceSample> got;
  std::array<DeviceSample, 64> buf;
  ASSERT_TRUE(eventually([&] {
    const std::size_t n = source->read(monotonic_now(), buf);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    return got.size() >= 30;
  }));
  const std::vector<std::string> cmds = unit.commands();
  const std::vector<std::string> want{"viper 19 2", "viper 7 0", "viper 0 0", "viper 10 1",
                                      "viper 19 0"};
  ASSERT_GE(cmds.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(cmds.begin(), cmds.begin() + 5), want);
  // Sensor 0 is station 1, the head; the same world pose as the Liberty's.
  const BaseFrame base = default_polhemus_base_frame();
  for (const DeviceSample& s : got) {
    const WirePose& w = kPoses[index(s.device)];
    Pose in_base;
    in_base.position = Vec3(static_cast<double>(w.x_cm), static_cast<double>(w.y_cm), static_cast<double>(w.z_cm)) * 0.01;
    in_base.orientation = Quat(static_cast<double>(w.qw), static_cast<double>(w.qx), static_cast<double>(w.qy), static_cast<double>(w.qz)).normalized();
    ASSERT_TRUE(s.pose.position.isApprox(base.to_world(s.device, in_base).position, 1e-6));
  }
  const SourceHealth h = source->health();
  EXPECT_EQ(h.decode_errors, 0u);
  EXPECT_NE(std::string(h.detail.data()).find("Viper"), std::string::npos);
  EXPECT_NE(std::string(h.detail.data()).find("stations 1,2,3"), std::string::npos)
      << h.detail.data();
  source.reset();
  EXPECT_EQ(unit.commands().back(), "viper 19 2");  // continuous output stopped
}

// A unit that never answers the active-station query is not streamed from: the opener
// says so in health, and keeps trying.
TEST(PolhemusSource, SilentUnitIsAnError) {
  class Silent final : public UsbBulkTransport {
   public:
    UsbIo write(std::span<const std::uint8_t> b) override { return {UsbIoStatus::ok, b.size()}; }
    UsbIo read(std::span<std::uint8_t>, int) override {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return {UsbIoStatus::timeout, 0};
    }
    const UsbDeviceIdentity& identity() const override { return id_; }

   private:
    UsbDeviceIdentity id_;
  };
  PolhemusOptions o = fast_options();
  o.reply_timeout_ms = 20;
  std::unique_ptr<DeviceSource> source = create_polhemus_source(o, [] {
    return Result<std::unique_ptr<UsbBulkTransport>>(std::unique_ptr<UsbBulkTransport>(new Silent));
  });
  ASSERT_TRUE(eventually([&] {
    return std::string(source->health().detail.data()).find("active-station") != std::string::npos;
  }));
  EXPECT_EQ(source->health().connects, 0u);
  EXPECT_NE(source->health().link, LinkState::streaming);
}

}  // namespace
}  // namespace sparsebody
