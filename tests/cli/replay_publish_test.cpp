// `sparsebody replay --publish`: the daemon's wiring from the command line, as fast as
// possible and in real time, received on a loopback socket; its BVH is the offline
// replay's body.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "../support/osc_decode.hpp"
#include "../support/temp_dir.hpp"
#include "../support/udp_receiver.hpp"
#include "drivers/device_log/device_log.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "mocap/demo_motion.hpp"
#include "mocap/motion_loader.hpp"
#include "run_cli.hpp"

namespace sparsebody {
namespace {

// Counts /sparsebody/frame messages on a thread of its own, as a receiver would, until stopped.
class FrameCounter {
 public:
  FrameCounter() : thread_([this] {
      while (!stop_) {
        auto d = rx_.receive();
        if (!d) continue;
        std::vector<testing::OscMessage> all;
        if (!testing::decode_osc_packet(*d, all)) ++malformed_;
        for (const auto& m : all) frames_ += m.address == "/sparsebody/frame";
      }
    }) {}
  ~FrameCounter() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::uint16_t port() const { return rx_.port(); }
  std::size_t frames() const { return frames_; }
  std::size_t malformed() const { return malformed_; }

 private:
  testing::UdpReceiver rx_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> frames_{0}, malformed_{0};
  std::thread thread_;
};

TEST(ReplayPublish, PublishesEveryTickInRealTimeNextToItsRecording) {
  testing::TempDir dir;
  const std::string log = dir.file("devices.csv");
  ASSERT_TRUE(write_device_log(log, simulate_devices(make_demo_motion(3.0, 60.0), default_simulator_settings())));
  ASSERT_EQ(testing::run_cli("replay --log " + log + " --out-bvh " + dir.file("offline.bvh")).code, 0);

  FrameCounter rx;
  const auto r = testing::run_cli("replay --log " + log + " --publish osc=127.0.0.1:" +
                                  std::to_string(rx.port()) + " --out-bvh " + dir.file("live.bvh"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  rx.stop();
  EXPECT_NE(r.output.find("osc 127.0.0.1:" + std::to_string(rx.port())), std::string::npos) << r.output;
  auto offline = load_canonical_motion(dir.file("offline.bvh"));
  auto live = load_canonical_motion(dir.file("live.bvh"));
  ASSERT_TRUE(offline && live);
  const auto& a = offline.value().motion.frames;
  const auto& b = live.value().motion.frames;
  EXPECT_EQ(rx.frames(), b.size());  // one frame message per recorded tick, none lost
  EXPECT_EQ(rx.malformed(), 0u);
  // Real time ticks on the live grid, offline on the recording's: the same motion, at most a
  // tick's phase apart.
  ASSERT_NEAR(static_cast<double>(b.size()), static_cast<double>(a.size()), 3.0);
  for (std::size_t k = 0; k + 3 < std::min(a.size(), b.size()); k += 10)
    EXPECT_LT((a[k].root_position - b[k].root_position).norm(), 0.1) << k;
}

TEST(ReplayPublish, RealTimeTakesTheRecordingsDurationAndReportsLatency) {
  testing::TempDir dir;
  const std::string log = dir.file("devices.csv");
  ASSERT_TRUE(write_device_log(log, simulate_devices(make_demo_motion(2.0, 60.0), default_simulator_settings())));
  testing::UdpReceiver rx;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = testing::run_cli("replay --log " + log + " --realtime --publish vmc=127.0.0.1:" +
                                  std::to_string(rx.port()));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(took, 1.8);  // a 2 s recording, played at its own pace
  EXPECT_NE(r.output.find("sample to datagram p50"), std::string::npos) << r.output;
  auto first = rx.receive();
  ASSERT_TRUE(first.has_value());
  std::vector<testing::OscMessage> all;
  ASSERT_TRUE(testing::decode_osc_packet(*first, all));
  EXPECT_EQ(all.front().address, "/VMC/Ext/OK");
}

TEST(ReplayPublish, ABadPublishOptionIsOneLine) {
  const auto r = testing::run_cli("replay --bvh x.bvh --publish webcam");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--publish webcam: give vmc, vrchat or osc"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sparsebody
