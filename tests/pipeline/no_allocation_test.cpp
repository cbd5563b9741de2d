// Proves the aligner's per-tick path allocates nothing: every malloc in this binary is
// counted (tests/support/malloc_counter.hpp), and the steady-state loop (push samples, pull ticks, compute features, push
// into the 60-frame window) must not move the count.
#include <gtest/gtest.h>

#include "../support/malloc_counter.hpp"
#include "pipeline/aligner.hpp"
#include "pipeline/feature_window.hpp"
#include "trajectories.hpp"

namespace sparsebody {
namespace {

TEST(PipelineRealTime, NoHeapAllocationPerTick) {
  const auto samples = testing::sample_devices(
      {testing::constant_velocity(Vec3(0, 1.6, 0), Vec3(0.5, 0, 1)),
       testing::constant_angular_velocity(Vec3(0.3, 1, 0), Vec3::UnitY(), 1.0, Quat::Identity()),
       testing::constant_velocity(Vec3(-0.3, 1, 0), Vec3(0, 0.2, 0))},
      testing::typical_timing(), 5.0);
  for (LatePolicy policy : {LatePolicy::wait, LatePolicy::extrapolate}) {
    AlignerConfig config;
    config.policy = policy;
    Aligner aligner(config);
    FeatureExtractor extractor;
    ModelWindow window;
    AlignedFrame frame;
    FeatureFrame features;
    std::size_t ticks = 0;
    const long before = testing::allocations();
    for (const auto& s : samples) {
      aligner.push(s);
      while (aligner.next_tick(s.t_ns, frame)) {
        extractor.compute(frame, features);
        window.push(features);
        ++ticks;
      }
    }
    EXPECT_EQ(testing::allocations() - before, 0);
    EXPECT_GT(ticks, 120u);  // 5 s at 30 Hz
  }
}

}  // namespace
}  // namespace sparsebody
