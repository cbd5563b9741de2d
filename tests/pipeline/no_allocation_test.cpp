// Proves the per-tick path allocates nothing: every operator new in this binary is
// counted, and the steady-state loop (push samples, pull ticks, compute features, push
// into the 60-frame window) must not move the count.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "pipeline/aligner.hpp"
#include "pipeline/feature_window.hpp"
#include "trajectories.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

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
    const long before = g_allocations.load();
    for (const auto& s : samples) {
      aligner.push(s);
      while (aligner.next_tick(s.t_ns, frame)) {
        extractor.compute(frame, features);
        window.push(features);
        ++ticks;
      }
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_GT(ticks, 250u);
  }
}

}  // namespace
}  // namespace sparsebody
