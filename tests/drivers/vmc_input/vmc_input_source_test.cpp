// The VMC input source end to end over loopback: real datagrams from liblo's oscsend
// (liblo-tools) and from a plain UDP socket, read back as samples in our frame with their
// roles, and the health counts. No timing thresholds: only generous deadlines.
#include "drivers/vmc_input/vmc_input_source.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "tests/drivers/vmc_input/liblo_encode.hpp"
#include "tests/support/process.hpp"
#include "tests/support/udp_receiver.hpp"
#include "tests/support/temp_dir.hpp"

namespace sparsebody {
namespace {

using namespace std::chrono_literals;
using testing::Bytes;

std::unique_ptr<DeviceSource> open_source(VmcInputOptions options = {}) {
  options.port = 0;
  auto s = create_vmc_input_source(options);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? std::move(s).value() : nullptr;
}

void drain(DeviceSource& source, std::vector<DeviceSample>& into) {
  std::array<DeviceSample, 64> buffer;
  while (const std::size_t n = source.read(monotonic_now(), buffer))
    into.insert(into.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
}

std::string detail(const DeviceSource& source) { return std::string(source.health().detail.data()); }

bool has_role(const std::vector<DeviceSample>& samples, DeviceRole role) {
  for (const DeviceSample& s : samples)
    if (s.device == role) return true;
  return false;
}

const DeviceSample* last_of(const std::vector<DeviceSample>& samples, DeviceRole role) {
  const DeviceSample* found = nullptr;
  for (const DeviceSample& s : samples)
    if (s.device == role) found = &s;
  return found;
}

// Waits until the source has read `n` datagrams in all.
bool wait_for_reports(const DeviceSource& source, std::uint64_t n) {
  return testing::eventually([&] { return source.health().reports >= n; }, 10s);
}

TEST(VmcInputSource, OscsendDevicesArriveInOurFrameWithGuessedRoles) {
  auto source = open_source();
  ASSERT_TRUE(source);
  EXPECT_EQ(source->info().kind, "vmc-input");
  EXPECT_FALSE(source->finished());
  const std::string port = std::to_string(testing::port_of(source->info().name));
  EXPECT_TRUE(testing::eventually([&] { return detail(*source).starts_with("listening on 127.0.0.1:" + port); }, 10s))
      << detail(*source);

  testing::TempDir dir;
  const auto oscsend = [&](std::vector<std::string> args) {
    std::vector<std::string> argv = {"oscsend", "127.0.0.1", port};
    argv.insert(argv.end(), args.begin(), args.end());
    testing::Process p(argv, dir.file("out"), dir.file("err"));
    const std::optional<int> status = p.wait(10s);
    ASSERT_TRUE(status) << "oscsend did not finish";
    ASSERT_EQ(*status, 0) << "oscsend failed (is liblo-tools installed?)";
  };
  const TimeNs before = monotonic_now();
  // Unity's frame: the left controller at Unity's -X, the right one at +X; the left one
  // yawed 90 degrees to the right.
  std::vector<DeviceSample> samples;
  for (int round = 0; round < 20; ++round) {
    oscsend({"/VMC/Ext/Hmd/Pos", "sfffffff", "LHR-HMD", "0.1", "1.6", "0.2", "0", "0", "0", "1"});
    oscsend({"/VMC/Ext/Con/Pos", "sfffffff", "LHR-L", "-0.2", "1.0", "0.3", "0", "0.70710678", "0",
             "0.70710678"});
    oscsend({"/VMC/Ext/Con/Pos", "sfffffff", "LHR-R", "0.4", "1.1", "0.3", "0", "0", "0", "1"});
    // The hands are told apart once both were seen: the first one's first pose has no role.
    oscsend({"/VMC/Ext/Con/Pos", "sfffffff", "LHR-L", "-0.2", "1.0", "0.3", "0", "0.70710678", "0",
             "0.70710678"});
    if (HasFatalFailure()) return;
    const bool all = testing::eventually(
        [&] {
          drain(*source, samples);
          return has_role(samples, DeviceRole::head) && has_role(samples, DeviceRole::left_hand) &&
                 has_role(samples, DeviceRole::right_hand);
        },
        2s);
    if (all) break;
  }
  const TimeNs after = monotonic_now();
  const DeviceSample* head = last_of(samples, DeviceRole::head);
  const DeviceSample* left = last_of(samples, DeviceRole::left_hand);
  const DeviceSample* right = last_of(samples, DeviceRole::right_hand);
  ASSERT_TRUE(head && left && right) << detail(*source);

  EXPECT_TRUE(head->pose.position.isApprox(Vec3(-0.1, 1.6, 0.2), 1e-6)) << head->pose.position.transpose();
  EXPECT_TRUE(head->pose.orientation.coeffs().isApprox(Quat::Identity().coeffs(), 1e-6));
  EXPECT_TRUE(left->pose.position.isApprox(Vec3(0.2, 1.0, 0.3), 1e-6)) << left->pose.position.transpose();
  EXPECT_TRUE((left->pose.orientation * Vec3::UnitZ()).isApprox(Vec3(-1, 0, 0), 1e-6));  // facing our -X
  EXPECT_TRUE(right->pose.position.isApprox(Vec3(-0.4, 1.1, 0.3), 1e-6)) << right->pose.position.transpose();
  for (const DeviceSample& s : samples) {
    EXPECT_GE(s.t_ns, before);
    EXPECT_LE(s.t_ns, after);
  }

  const SourceHealth h = source->health();
  EXPECT_GE(h.reports, 3u);
  EXPECT_EQ(h.decode_errors, 0u);
  EXPECT_EQ(h.link, LinkState::streaming);
  EXPECT_FALSE(h.finished);
  const std::string d = detail(*source);
  EXPECT_NE(d.find("3 of 3 devices: HMD LHR-HMD head, Con LHR-"), std::string::npos) << d;
  EXPECT_NE(d.find("Con LHR-L left_hand"), std::string::npos) << d;
  EXPECT_NE(d.find("Con LHR-R right_hand"), std::string::npos) << d;
  EXPECT_NE(d.find("from 127.0.0.1:"), std::string::npos) << d;
  std::cout << "health detail: " << d << "\n";
}

TEST(VmcInputSource, CountsGarbageAndIgnoresOtherVmc) {
  auto source = open_source();
  ASSERT_TRUE(source);
  testing::UdpSender send(testing::port_of(source->info().name));
  ASSERT_TRUE(send.send(testing::bytes_of("hello")));                       // not a multiple of 4
  ASSERT_TRUE(send.send(Bytes(64, std::byte{0xff})));                       // neither message nor bundle
  lo_message unknown = lo_message_new();
  lo_message_add_int32(unknown, 1);
  ASSERT_TRUE(send.send(testing::serialise(unknown, "/avatar/parameters/Viseme")));
  lo_message ok = lo_message_new();
  lo_message_add_int32(ok, 1);
  ASSERT_TRUE(send.send(testing::serialise(ok, "/VMC/Ext/OK")));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(send.send(testing::vmc_pose_packet("/VMC/Ext/Hmd/Pos", "H", {nan, 1.6f, 0, 0, 0, 0, 1})));
  ASSERT_TRUE(wait_for_reports(*source, 5));

  const SourceHealth h = source->health();
  EXPECT_EQ(h.reports, 5u);
  EXPECT_EQ(h.decode_errors, 4u);  // all but /VMC/Ext/OK
  std::vector<DeviceSample> samples;
  drain(*source, samples);
  EXPECT_TRUE(samples.empty());
  std::string d;
  EXPECT_TRUE(testing::eventually(
      [&] {
        // The detail is redone at most every 100 ms: wait for the one that has seen all five.
        d = detail(*source);
        return d.find("ignored 1") != std::string::npos && d.find("refused 1") != std::string::npos;
      },
      10s))
      << d;
  EXPECT_NE(d.find("refused 1 (NaN or infinity)"), std::string::npos) << d;
  EXPECT_NE(d.find("unknown 1"), std::string::npos) << d;
  EXPECT_NE(d.find("malformed 2"), std::string::npos) << d;
  EXPECT_TRUE(d.starts_with("no devices yet; waiting for an HMD; refused 1")) << d;
}

TEST(VmcInputSource, ConfiguredRolesABundleAndLocalPreferredOncePresent) {
  VmcInputOptions options;
  options.roles = {{"TRK-HEAD", DeviceRole::head}, {"C-L", DeviceRole::left_hand}, {"C-R", DeviceRole::right_hand}};
  auto source = open_source(options);
  ASSERT_TRUE(source);
  EXPECT_EQ(source->info().roles, (std::array<bool, kDeviceCount>{true, true, true}));
  testing::UdpSender send(testing::port_of(source->info().name));

  lo_bundle b = lo_bundle_new(testing::kLoImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/Tra/Pos", testing::vmc_pose("TRK-HEAD", {0, 1.7f, 0, 0, 0, 0, 1}));
  lo_bundle_add_message(b, "/VMC/Ext/Con/Pos", testing::vmc_pose("C-L", {-0.3f, 1, 0, 0, 0, 0, 1}));
  lo_bundle_add_message(b, "/VMC/Ext/Con/Pos", testing::vmc_pose("C-R", {0.3f, 1, 0, 0, 0, 0, 1}));
  lo_bundle_add_message(b, "/VMC/Ext/Hmd/Pos", testing::vmc_pose("HMD-X", {0, 1.6f, 0, 0, 0, 0, 1}));
  ASSERT_TRUE(send.send(testing::serialise(b)));
  // The left controller's /Pos, then its /Local, then /Pos again: ignored from then on.
  ASSERT_TRUE(send.send(testing::vmc_pose_packet("/VMC/Ext/Con/Pos/Local", "C-L", {-0.25f, 1, 0, 0, 0, 0, 1})));
  ASSERT_TRUE(send.send(testing::vmc_pose_packet("/VMC/Ext/Con/Pos", "C-L", {-0.5f, 1, 0, 0, 0, 0, 1})));
  ASSERT_TRUE(wait_for_reports(*source, 3));

  std::vector<DeviceSample> samples;
  ASSERT_TRUE(testing::eventually(
      [&] {
        drain(*source, samples);
        return samples.size() >= 4;
      },
      10s));
  ASSERT_EQ(samples.size(), 4u);
  // The bundle's three, at one arrival time, then the /Local one.
  EXPECT_EQ(samples[0].device, DeviceRole::head);
  EXPECT_TRUE(samples[0].pose.position.isApprox(Vec3(0, 1.7, 0), 1e-6));
  EXPECT_EQ(samples[1].device, DeviceRole::left_hand);
  EXPECT_TRUE(samples[1].pose.position.isApprox(Vec3(0.3, 1, 0), 1e-6));
  EXPECT_EQ(samples[2].device, DeviceRole::right_hand);
  EXPECT_EQ(samples[0].t_ns, samples[1].t_ns);
  EXPECT_EQ(samples[1].t_ns, samples[2].t_ns);
  EXPECT_EQ(samples[3].device, DeviceRole::left_hand);
  EXPECT_TRUE(samples[3].pose.position.isApprox(Vec3(0.25, 1, 0), 1e-6)) << samples[3].pose.position.transpose();
  EXPECT_GE(samples[3].t_ns, samples[2].t_ns);

  EXPECT_EQ(source->health().decode_errors, 0u);
  std::string d;
  EXPECT_TRUE(testing::eventually(
      [&] {
        d = detail(*source);
        return d.find("ignored 1") != std::string::npos;
      },
      10s))
      << d;
  EXPECT_NE(d.find("3 of 4 devices: Tra TRK-HEAD head, Con C-L left_hand, Con C-R right_hand"), std::string::npos)
      << d;
  EXPECT_NE(d.find("unassigned: HMD HMD-X"), std::string::npos) << d;
}

TEST(VmcInputSource, TakesOnlyTheFormAskedFor) {
  VmcInputOptions options;
  options.roles = {{"T", DeviceRole::head}};
  options.form = VmcPoseForm::pos;
  auto source = open_source(options);
  ASSERT_TRUE(source);
  EXPECT_EQ(source->info().roles, (std::array<bool, kDeviceCount>{true, false, false}));
  testing::UdpSender send(testing::port_of(source->info().name));
  ASSERT_TRUE(send.send(testing::vmc_pose_packet("/VMC/Ext/Tra/Pos/Local", "T", {0, 1, 0, 0, 0, 0, 1})));
  ASSERT_TRUE(send.send(testing::vmc_pose_packet("/VMC/Ext/Tra/Pos", "T", {0, 2, 0, 0, 0, 0, 1})));
  ASSERT_TRUE(send.send(testing::vmc_pose_packet("/VMC/Ext/Tra/Pos/Local", "T", {0, 3, 0, 0, 0, 0, 1})));
  ASSERT_TRUE(wait_for_reports(*source, 3));
  std::vector<DeviceSample> samples;
  ASSERT_TRUE(testing::eventually(
      [&] {
        drain(*source, samples);
        return !samples.empty();
      },
      10s));
  drain(*source, samples);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_DOUBLE_EQ(samples[0].pose.position.y(), 2.0);
}

TEST(VmcInputSource, TwoSourcesOfThisProgramShareAPortAcrossAReload) {
  // A reload makes the next session's source before the running one stops.
  auto running = open_source();
  ASSERT_TRUE(running);
  VmcInputOptions same;
  same.port = testing::port_of(running->info().name);
  auto next = create_vmc_input_source(same);
  ASSERT_TRUE(next) << next.error().message;
}

TEST(VmcInputSource, ABindFailureSaysWhereAndWhatToDo) {
  // Another program holds the port (a socket of its own, not shared).
  testing::UdpReceiver other_program;
  const std::uint16_t port = other_program.port();
  VmcInputOptions taken;
  taken.port = port;
  auto second = create_vmc_input_source(taken);
  ASSERT_FALSE(second);
  const std::string& m = second.error().message;
  EXPECT_NE(m.find("127.0.0.1:" + std::to_string(port)), std::string::npos) << m;
  EXPECT_NE(m.find("another program already listens there"), std::string::npos) << m;

  VmcInputOptions elsewhere;
  elsewhere.host = "192.0.2.1";  // TEST-NET-1: never this machine's
  elsewhere.port = 0;
  auto third = create_vmc_input_source(elsewhere);
  if (third) {
    ADD_FAILURE() << "bound 192.0.2.1: is net.ipv4.ip_nonlocal_bind set on this machine?";
  } else {
    EXPECT_NE(third.error().message.find("192.0.2.1:0"), std::string::npos) << third.error().message;
    EXPECT_NE(third.error().message.find("no such address"), std::string::npos) << third.error().message;
  }

  VmcInputOptions bad_roles;
  bad_roles.port = 0;
  bad_roles.roles = {{"A", DeviceRole::head}, {"B", DeviceRole::head}};
  auto fourth = create_vmc_input_source(bad_roles);
  ASSERT_FALSE(fourth);
  EXPECT_NE(fourth.error().message.find("head is given to both"), std::string::npos);
}

}  // namespace
}  // namespace sparsebody
