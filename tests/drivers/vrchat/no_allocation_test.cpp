// The VRChat source allocates nothing per datagram: VRChat's pose bundles, refused poses,
// ignored and unknown addresses and garbage, received, decoded and queued (and the health
// detail redone, the OSCQuery service's counts included) while every malloc of every
// thread is counted (tests/support/malloc_counter.hpp). Without mDNS: avahi's thread
// allocates as it pleases, and its state is read under a lock at most every 100 ms.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <thread>

#include "../../support/malloc_counter.hpp"
#include "drivers/vrchat/vrchat_source.hpp"
#include "tests/drivers/vmc_input/liblo_encode.hpp"
#include "tests/drivers/vrchat/source_ports.hpp"
#include "tests/support/process.hpp"

namespace sparsebody {
namespace {

using namespace std::chrono_literals;
using testing::Bytes;

lo_message six(std::array<float, 6> v) {
  lo_message m = lo_message_new();
  for (const float x : v) lo_message_add_float(m, x);
  return m;
}

TEST(VrchatRealTime, ADatagramAllocatesNothing) {
  VrchatSourceOptions options;
  options.advertise = false;  // avahi's own thread allocates as it pleases
  auto created = create_vrchat_source(options);
  ASSERT_TRUE(created) << created.error().message;
  DeviceSource& source = *created.value();
  testing::UdpSender send(testing::vrchat_ports(source.info().name).osc);

  // Encoded up front (liblo allocates).
  const auto frame = [](float x) {
    lo_bundle b = lo_bundle_new(testing::kLoImmediate);
    lo_bundle_add_message(b, "/tracking/vrsystem/head/pose", six({x, 1.6f, 0, 5, 30, 0}));
    lo_bundle_add_message(b, "/tracking/vrsystem/leftwrist/pose",
                          six({x - 0.3f, 1, 0.2f, 0, 0, 90}));
    lo_bundle_add_message(b, "/tracking/vrsystem/rightwrist/pose",
                          six({x + 0.3f, 1, 0.2f, 0, 0, -90}));
    return testing::serialise(b);
  };
  std::vector<Bytes> datagrams = {frame(0.0f), frame(0.1f), frame(-0.1f)};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  datagrams.push_back(
      testing::serialise(six({nan, 1, 0, 0, 0, 0}), "/tracking/vrsystem/head/pose"));
  datagrams.push_back(testing::serialise(six({0, 0, 0, 0, 0, 0}), "/avatar/parameters/Viseme"));
  datagrams.push_back(testing::serialise(six({0, 0, 0, 0, 0, 0}), "/elsewhere"));
  datagrams.push_back(testing::bytes_of("garbage!!"));
  std::array<DeviceSample, 256> out;
  std::size_t samples = 0;

  for (const Bytes& d : datagrams) ASSERT_TRUE(send.send(d));
  ASSERT_TRUE(
      testing::eventually([&] { return source.health().reports >= datagrams.size(); }, 10s));
  while (source.read(monotonic_now(), out) > 0) {
  }
  std::this_thread::sleep_for(300ms);  // and the detail is redone once more

  const long probe = testing::allocations();
  void* (*volatile allocate)(std::size_t) = std::malloc;  // not optimised away
  std::free(allocate(16));                                // the counter itself works
  ASSERT_GT(testing::allocations(), probe);

  constexpr int kRounds = 300;
  const std::uint64_t reports_before = source.health().reports;
  const long before = testing::allocations();
  for (int round = 0; round < kRounds; ++round) {
    for (const Bytes& d : datagrams) send.send(d);
    samples += source.read(monotonic_now(), out);
    if (round % 4 == 3) std::this_thread::sleep_for(10ms);  // the socket's buffer never fills
  }
  const std::uint64_t sent = kRounds * datagrams.size();
  testing::eventually(
      [&] {
        samples += source.read(monotonic_now(), out);
        return source.health().reports >= reports_before + sent;
      },
      20s);
  std::this_thread::sleep_for(1500ms);  // silent: the detail says so, counting seconds
  const long after = testing::allocations();

  const std::uint64_t received = source.health().reports - reports_before;
  EXPECT_GE(received, sent / 2) << received << " datagrams of " << sent << " arrived";
  EXPECT_GT(samples, 0u);
  EXPECT_EQ(after - before, 0) << "allocations while " << sent << " datagrams arrived";
  EXPECT_NE(std::string(source.health().detail.data()).find("VRChat silent for"), std::string::npos)
      << source.health().detail.data();
}

}  // namespace
}  // namespace sparsebody
