// A tracker's whole tick (push samples, align, features, network, 6D decoding, FK,
// anchoring) allocates nothing, for every weight file shipped in model/weights and the
// test fixtures, the IK baseline and a tracker without a model; at the model's cadence
// and at every tick; with either late-device policy; across a reset and a clock jump
// (new streams). Every malloc is counted (tests/support/malloc_counter.hpp), so Eigen's
// aligned_malloc is seen too, not only operator new.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "../support/malloc_counter.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "mocap/demo_motion.hpp"
#include "tracker/body_tracker.hpp"

namespace sparsebody {
namespace {

// The check itself: if it did not see Eigen's and the standard library's allocations, a
// pass below would mean nothing.
TEST(TrackerRealTime, TheCounterSeesEveryKindOfAllocation) {
  long before = testing::allocations();
  Eigen::MatrixXf m(300, 300);  // Eigen's aligned_malloc: malloc, not operator new
  m.setZero();
  EXPECT_GT(testing::allocations(), before);
  before = testing::allocations();
  std::vector<int> v(1000, 1);
  EXPECT_GT(testing::allocations(), before);
  before = testing::allocations();
  // A scaled product is evaluated into a temporary: the pattern the runtime avoids.
  Eigen::MatrixXf a = Eigen::MatrixXf::Ones(64, 16), b = Eigen::MatrixXf::Ones(64, 16);
  Eigen::MatrixXf c(64, 64);
  before = testing::allocations();
  c.noalias() = (a * b.transpose()) * 0.5f;
  EXPECT_GT(testing::allocations(), before);
  EXPECT_EQ(v[0] + static_cast<int>(m(0, 0)) + static_cast<int>(c(0, 0) > 0), 2);
}

std::vector<std::string> weight_files() {
  std::vector<std::string> files;
  for (const char* dir : {"/model/weights", "/model/testdata"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(SPARSEBODY_SOURCE_DIR) + dir))
      if (e.path().extension() == ".safetensors") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Pushes `samples` (shifted by `shift`) and polls after each; returns the ticks produced.
std::size_t run(BodyTracker& tracker, const std::vector<DeviceSample>& samples, TimeNs shift) {
  TrackerTick tick;
  std::size_t ticks = 0;
  for (DeviceSample s : samples) {
    s.t_ns += shift;
    tracker.push(s);
    while (tracker.poll(s.t_ns, tick)) ++ticks;
  }
  return ticks;
}

void expect_no_allocation(const std::shared_ptr<const BodyModel>& model, const std::string& name,
                          const Motion& motion, const std::vector<DeviceSample>& samples) {
  for (LatePolicy policy : {LatePolicy::wait, LatePolicy::extrapolate})
    for (int cadence : {0, 1}) {
      TrackerOptions o;
      o.align.policy = policy;
      o.embedding_cadence = cadence;
      auto tracker = BodyTracker::create(model, o);
      ASSERT_TRUE(tracker.ok()) << tracker.error().message;
      const std::vector<DeviceSample> warm(samples.begin(), samples.begin() + 200);
      run(tracker.value(), warm, 0);
      auto source = create_simulated_source(motion, default_simulator_settings(),
                                            Playback{Playback::Pace::real_time, 1.0, false});
      const long before = testing::allocations();
      std::size_t ticks = run(tracker.value(), samples, 1'000'000'000);
      tracker.value().reset();  // a new stream
      ticks += run(tracker.value(), samples, 30'000'000'000);
      ticks += run(tracker.value(), samples, 60'000'000'000);  // a clock jump: another
      // A source handing samples over in real time, through push_from.
      TrackerTick tick;
      for (TimeNs now = 100'000'000'000; !source->finished(); now += 5'000'000) {
        tracker.value().push_from(*source, now);
        while (tracker.value().poll(now, tick)) ++ticks;
      }

      EXPECT_EQ(testing::allocations() - before, 0)
          << name << ", policy " << static_cast<int>(policy) << ", cadence " << cadence;
      EXPECT_GT(ticks, 200u) << name;
      EXPECT_GE(tracker.value().stats().clock_jumps, 1u) << name;
    }
}

TEST(TrackerRealTime, NoHeapAllocationPerTickForEveryWeightFile) {
  const Motion motion = make_demo_motion(4.0, 60.0);
  const auto samples = simulate_devices(motion, default_simulator_settings());
  const auto files = weight_files();
  ASSERT_GE(files.size(), 6u);  // three shipped models, three parity fixtures
  for (const std::string& file : files) {
    auto model = BodyModel::load(file);
    ASSERT_TRUE(model.ok()) << model.error().message;
    expect_no_allocation(model.value(), file, motion, samples);
  }
  expect_no_allocation(BodyModel::ik_baseline(), "ik", motion, samples);
  expect_no_allocation(nullptr, "features only", motion, samples);
}

}  // namespace
}  // namespace sparsebody
