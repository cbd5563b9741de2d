// The VMC input source allocates nothing per datagram: good bundles, refused poses,
// unknown addresses and garbage, received, decoded, assigned and queued while every malloc
// of every thread is counted (tests/support/malloc_counter.hpp).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <thread>

#include "../../support/malloc_counter.hpp"
#include "drivers/vmc_input/vmc_input_source.hpp"
#include "tests/drivers/vmc_input/liblo_encode.hpp"
#include "tests/support/process.hpp"

namespace sparsebody {
namespace {

using namespace std::chrono_literals;
using testing::Bytes;

TEST(VmcInputRealTime, ADatagramAllocatesNothing) {
  VmcInputOptions options;
  options.port = 0;
  auto created = create_vmc_input_source(options);
  ASSERT_TRUE(created) << created.error().message;
  DeviceSource& source = *created.value();
  testing::UdpSender send(testing::port_of(source.info().name));

  // Encoded up front (liblo allocates).
  const auto frame = [](float x) {
    lo_bundle b = lo_bundle_new(testing::kLoImmediate);
    lo_bundle_add_message(b, "/VMC/Ext/Hmd/Pos", testing::vmc_pose("LHR-HMD", {x, 1.6f, 0, 0, 0, 0, 1}));
    lo_bundle_add_message(b, "/VMC/Ext/Con/Pos", testing::vmc_pose("LHR-L", {x - 0.3f, 1, 0.2f, 0, 0, 0, 1}));
    lo_bundle_add_message(b, "/VMC/Ext/Con/Pos", testing::vmc_pose("LHR-R", {x + 0.3f, 1, 0.2f, 0, 0, 0, 1}));
    lo_bundle_add_message(b, "/VMC/Ext/Tra/Pos", testing::vmc_pose("TRK", {x, 1, 0, 0, 0, 0, 1}));
    lo_message t = lo_message_new();
    lo_message_add_float(t, 1.0f);
    lo_bundle_add_message(b, "/VMC/Ext/T", t);
    return testing::serialise(b);
  };
  std::vector<Bytes> datagrams = {frame(0.0f), frame(0.1f), frame(-0.1f)};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  datagrams.push_back(testing::vmc_pose_packet("/VMC/Ext/Con/Pos", "LHR-L", {nan, 1, 0, 0, 0, 0, 1}));
  lo_message unknown = lo_message_new();
  lo_message_add_int32(unknown, 1);
  datagrams.push_back(testing::serialise(unknown, "/avatar/parameters/Viseme"));
  datagrams.push_back(testing::bytes_of("garbage!!"));
  datagrams.push_back(testing::vmc_pose_packet("/VMC/Ext/Con/Pos/Local", "LHR-L", {-0.3f, 1, 0.2f, 0, 0, 0, 1}));
  std::array<DeviceSample, 256> out;
  std::size_t samples = 0;

  // The first ones guess the roles and fill the device table.
  for (const Bytes& d : datagrams) ASSERT_TRUE(send.send(d));
  ASSERT_TRUE(testing::eventually([&] { return source.health().reports >= datagrams.size(); }, 10s));
  while (source.read(monotonic_now(), out) > 0) {
  }
  std::this_thread::sleep_for(300ms);  // and the detail is redone once more

  const long probe = testing::allocations();
  void* (*volatile allocate)(std::size_t) = std::malloc;  // not optimised away
  std::free(allocate(16));  // the counter itself works
  ASSERT_GT(testing::allocations(), probe);

  constexpr int kRounds = 300;
  const std::uint64_t reports_before = source.health().reports;
  const long before = testing::allocations();
  for (int round = 0; round < kRounds; ++round) {
    for (const Bytes& d : datagrams) send.send(d);
    samples += source.read(monotonic_now(), out);
    // Pauses, so that the socket's buffer never fills (and the detail is redone meanwhile).
    if (round % 4 == 3) std::this_thread::sleep_for(10ms);
  }
  const std::uint64_t sent = kRounds * datagrams.size();
  testing::eventually(
      [&] {
        samples += source.read(monotonic_now(), out);
        return source.health().reports >= reports_before + sent;
      },
      20s);
  std::this_thread::sleep_for(300ms);
  const long after = testing::allocations();

  // Loopback drops only when the receive buffer is full, which is not what this checks.
  const std::uint64_t received = source.health().reports - reports_before;
  EXPECT_GE(received, sent / 2) << received << " datagrams of " << sent << " arrived";
  EXPECT_GT(samples, 0u);
  EXPECT_EQ(after - before, 0) << "allocations while " << kRounds * datagrams.size() << " datagrams arrived";
  EXPECT_NE(std::string(source.health().detail.data()).find("3 of 4 devices"), std::string::npos)
      << source.health().detail.data();
}

}  // namespace
}  // namespace sparsebody
