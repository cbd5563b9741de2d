// The daemon's path from sample to datagram allocates nothing per tick: a Session (the
// daemon's wiring) on the shipped default weights, fed by a device source in real time,
// publishing VMC, VRChat OSC and plain OSC over real loopback sockets and handing each tick
// to the web viewer's feed (emptied by a thread as the viewer's does). Every malloc of
// every thread is counted (tests/support/malloc_counter.hpp) while it runs.
#include <gtest/gtest.h>

#include <thread>

#include "../support/malloc_counter.hpp"
#include "daemon/session.hpp"
#include "publish/bvh_recorder.hpp"
#include "mocap/demo_motion.hpp"
#include "core/forward_kinematics.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/udp_receiver.hpp"
#include "viewer/view_publisher.hpp"

namespace sparsebody {
namespace {

using namespace std::chrono_literals;

TEST(DaemonRealTime, ASessionAllocatesNothingWhileItRuns) {
  // Never read: once their kernel buffers are full the kernel drops what arrives, as it
  // would for a slow receiver; the sender does not see it.
  testing::UdpReceiver vmc, vrchat, osc;
  DaemonConfig config;
  config.file = "test";
  config.model = "sparsebody";
  SourceConfig demo;
  demo.kind = SourceConfig::Kind::demo;
  config.sources.push_back(demo);
  PublisherConfig p;
  p.kind = PublisherConfig::Kind::vmc;
  p.port = vmc.port();
  config.publishers.push_back(p);
  p.kind = PublisherConfig::Kind::vrchat;
  p.port = vrchat.port();
  config.publishers.push_back(p);
  p.kind = PublisherConfig::Kind::osc;
  p.port = osc.port();
  config.publishers.push_back(p);
  testing::TempDir dir;
  config.calibration_file = (dir.path() / "none.toml").string();
  auto session = Session::create(config);
  ASSERT_TRUE(session) << session.error().message;
  auto feed = std::make_shared<ViewFeed>();
  ASSERT_TRUE(session.value()->add_publisher(create_view_publisher(feed, "http://127.0.0.1:39545/")));
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> viewed{0};
  std::thread viewer([&] {
    ViewTick t;
    while (!done.load()) {
      while (feed->pop(t)) viewed.fetch_add(t.joints[15][1] > 0.5f ? 1 : 0);  // a head up high
      std::this_thread::sleep_for(5ms);
    }
  });
  auto snapshot = std::make_unique<SessionSnapshot>();

  session.value()->start();
  std::this_thread::sleep_for(1500ms);  // the first ticks fill the window and the state
  session.value()->snapshot(*snapshot);
  const std::uint64_t ticks_before = snapshot->ticks;
  const long before = testing::allocations();
  std::this_thread::sleep_for(3s);
  const long after = testing::allocations();
  session.value()->snapshot(*snapshot);
  ASSERT_TRUE(session.value()->stop());
  done.store(true);
  viewer.join();

  EXPECT_GE(snapshot->ticks - ticks_before, 80u);  // 3 s at 30 Hz
  EXPECT_GE(viewed.load(), snapshot->ticks - ticks_before);
  ASSERT_EQ(session.value()->publishers().size(), 4u);
  for (const auto& pub : session.value()->publishers()) {
    if (pub->networked())
      EXPECT_GT(pub->stats().send.datagrams, 80u) << pub->kind();
    else
      EXPECT_GE(pub->stats().ticks, snapshot->ticks) << pub->kind();  // the snapshot is from before stop()
    EXPECT_EQ(pub->stats().dropped, 0u) << pub->kind();
  }
  EXPECT_EQ(after - before, 0) << "allocations while " << snapshot->ticks - ticks_before
                               << " ticks went out";
}

TEST(DaemonRealTime, TheBvhRecorderQueuesWithoutAllocating) {
  testing::TempDir dir;
  auto recorder = create_bvh_recorder({(dir.path() / "b.bvh").string(), true, LengthUnit::centimetres, 30.0});
  ASSERT_TRUE(recorder);
  const Skeleton s = Skeleton::standard();
  const Motion motion = make_demo_motion(4.0, 30.0);
  std::vector<TrackerTick> ticks(motion.frames.size());
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    ticks[k].has_body = true;
    ticks[k].body.local_rotations = motion.frames[k].local_rotations;
    forward_kinematics(s, motion.frames[k], ticks[k].body.world);
  }
  const PublishContext context{&s, false, 0};
  long counted = 0;
  {
    testing::CountOnlyThisThread only;  // the recorder's writer thread formats and allocates
    const long before = testing::allocations();
    for (const TrackerTick& t : ticks) recorder.value()->publish(t, context);
    counted = testing::allocations() - before;
  }
  EXPECT_EQ(counted, 0);
  ASSERT_TRUE(recorder.value()->close());
  EXPECT_EQ(recorder.value()->stats().ticks, ticks.size());
}

}  // namespace
}  // namespace sparsebody
