// The API's real-time claim: Tracker::push and Tracker::poll allocate nothing, over whole
// ticks of the shipped default model, from a stream's first tick on, across a reset and a
// clock jump, with both timings. Every malloc of the process is counted
// (tests/support/malloc_counter.hpp), so the library's internal allocations are seen too.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sparsebody/sparsebody.hpp"
#include "tests/support/malloc_counter.hpp"

namespace api = sparsebody::api;
using sparsebody::testing::allocations;

namespace {

// A person swaying in place: the headset at 90 Hz, the controllers at 60 Hz.
std::vector<api::Sample> swaying(std::int64_t start_ns, double seconds) {
  std::vector<api::Sample> out;
  const auto add = [&](api::Device d, std::int64_t t, double x, double y) {
    const double phase = 2.0 * M_PI * 0.5 * static_cast<double>(t - start_ns) * 1e-9;
    api::Sample s;
    s.t_ns = t;
    s.device = d;
    s.pose.position = {x + 0.05 * std::sin(phase), y + 0.02 * std::cos(phase), 0.1};
    s.pose.orientation = {std::cos(0.1 * phase), 0.0, std::sin(0.1 * phase), 0.0};
    out.push_back(s);
  };
  const auto end = start_ns + static_cast<std::int64_t>(seconds * 1e9);
  for (std::int64_t t = start_ns, h = start_ns; t < end; t += 1'000'000) {
    if ((t - start_ns) % 11'111'000 == 0) add(api::Device::head, t, 0.0, 1.6);
    if (t >= h) {
      add(api::Device::left_hand, t, 0.25, 1.0);
      add(api::Device::right_hand, t + 500'000, -0.25, 1.0);
      h += 16'666'000;
    }
  }
  return out;
}

long run_counting(api::Tracker& tracker, const std::vector<api::Sample>& samples,
                  std::size_t& ticks) {
  api::Body body;
  const long before = allocations();
  for (const api::Sample& s : samples) {
    (void)tracker.push(s);
    while (tracker.poll(s.t_ns, body)) ++ticks;
  }
  return allocations() - before;
}

}  // namespace

TEST(ApiNoAllocation, PushAndPollAllocateNothing) {
  auto model = api::Model::load("sparsebody");
  ASSERT_TRUE(model) << model.error().message;
  for (const auto timing : {api::TrackerSettings::Timing::wait_for_samples,
                            api::TrackerSettings::Timing::extrapolate}) {
    api::TrackerSettings settings;
    settings.timing = timing;
    auto tracker = api::Tracker::create(*model, settings);
    ASSERT_TRUE(tracker) << tracker.error().message;
    const auto first = swaying(1'000'000'000, 4.0);
    const auto after_jump = swaying(60'000'000'000, 2.0);  // a clock jump: a new stream
    std::size_t ticks = 0;
    EXPECT_EQ(run_counting(*tracker, first, ticks), 0);
    tracker->reset();
    EXPECT_EQ(run_counting(*tracker, first, ticks), 0);
    EXPECT_EQ(run_counting(*tracker, after_jump, ticks), 0);
    EXPECT_GT(ticks, 200u);
    EXPECT_EQ(tracker->counts().clock_jumps, 1u);
  }
}

// The counter sees the library's allocations: loading a model allocates.
TEST(ApiNoAllocation, CounterSeesTheLibrary) {
  const long before = allocations();
  auto model = api::Model::load("sparsebody");
  ASSERT_TRUE(model);
  EXPECT_GT(allocations() - before, 10);
}
