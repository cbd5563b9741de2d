#include "pipeline/aligner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../support/offline_alignment.hpp"
#include "trajectories.hpp"

namespace sparsebody {
namespace {

using testing::constant_velocity;

// The tests below were written for a 60 Hz grid, twice the model's default rate.
const AlignerConfig kConfig60 = [] {
  AlignerConfig c;
  c.rate_hz = 60.0;
  return c;
}();

const Vec3 kV0(0.5, 0.1, 1.2), kV1(-0.4, 0.3, 0.8), kV2(0.2, -0.5, 1.0);

std::array<testing::Trajectory, kDeviceCount> linear() {
  return {constant_velocity(Vec3(0, 1.6, 0), kV0), constant_velocity(Vec3(0.3, 1.0, 0.2), kV1),
          constant_velocity(Vec3(-0.3, 1.1, 0.1), kV2)};
}

void expect_exact(const AlignedFrame& f, const std::array<testing::Trajectory, kDeviceCount>& traj,
                  std::array<TimeNs, kDeviceCount> delay = {}) {
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const Pose want = traj[d](ns_to_seconds(f.t_ns - delay[d]));
    EXPECT_LT((f.poses[d].position - want.position).norm(), 1e-9) << d << " at " << f.t_ns;
  }
}

TEST(OfflineAlignment, TickGridFollowsTheDocumentedRule) {
  const auto timing = testing::typical_timing();
  const auto samples = testing::sample_devices(linear(), timing, 3.0);
  const auto a = testing::align_offline(samples, kConfig60);
  std::array<TimeNs, kDeviceCount> first{}, last{};
  first.fill(std::numeric_limits<TimeNs>::max());
  for (const auto& s : samples) {
    first[index(s.device)] = std::min(first[index(s.device)], s.t_ns);
    last[index(s.device)] = std::max(last[index(s.device)], s.t_ns);
  }
  const TimeNs start = *std::max_element(first.begin(), first.end());
  const TimeNs end = *std::min_element(last.begin(), last.end());
  ASSERT_FALSE(a.frames.empty());
  EXPECT_EQ(a.frames.front().t_ns, start);
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].t_ns, start + std::llround(static_cast<double>(k) * 1e9 / 60.0));
    EXPECT_EQ(a.frames[k].index, k);
    EXPECT_TRUE(a.frames[k].valid());
    expect_exact(a.frames[k], linear());
  }
  EXPECT_LE(a.frames.back().t_ns, end);
  EXPECT_GT(a.frames.back().t_ns + std::llround(1e9 / 60.0), end);  // the last one covered
}

TEST(OfflineAlignment, IrregularSampleInstantsStillInterpolateExactly) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<TimeNs> jitter(-3'000'000, 3'000'000);
  auto samples = testing::sample_devices(linear(), testing::typical_timing(), 2.0);
  const auto traj = linear();
  for (auto& s : samples) {
    s.t_ns += jitter(rng);
    s.pose = traj[index(s.device)](ns_to_seconds(s.t_ns));  // sampled when stamped
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  const auto a = testing::align_offline(samples, kConfig60);
  EXPECT_GT(a.frames.size(), 100u);
  for (const auto& f : a.frames) expect_exact(f, traj);
}

TEST(OfflineAlignment, ClockOffsetDelaysOnlyThatDevice) {
  auto samples = testing::sample_devices(linear(), testing::typical_timing(), 2.0);
  constexpr TimeNs kOffset = 30'000'000;
  for (auto& s : samples)
    if (s.device == DeviceRole::left_hand) s.t_ns += kOffset;
  std::stable_sort(samples.begin(), samples.end(),
                   [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  const auto a = testing::align_offline(samples, kConfig60);
  ASSERT_FALSE(a.frames.empty());
  for (const auto& f : a.frames) expect_exact(f, linear(), {0, kOffset, 0});
}

TEST(OfflineAlignment, ShortDropoutsInterpolateLongOnesAreLostAndRecover) {
  auto samples = testing::sample_devices(linear(), testing::typical_timing(), 4.0);
  // Right hand: a 100 ms gap (bridged) at 1 s and a 600 ms gap (lost) at 2 s.
  std::erase_if(samples, [](const DeviceSample& s) {
    const double t = ns_to_seconds(s.t_ns);
    return s.device == DeviceRole::right_hand && ((t > 1.0 && t < 1.1) || (t > 2.0 && t < 2.6));
  });
  const auto a = testing::align_offline(samples, kConfig60);
  std::size_t lost = 0;
  for (const auto& f : a.frames) {
    const double t = ns_to_seconds(f.t_ns);
    if (t > 2.0 && t < 2.6) {
      EXPECT_EQ(f.state[2], DeviceState::lost) << t;
      ++lost;
    } else {
      EXPECT_EQ(f.state[2], DeviceState::interpolated) << t;
      expect_exact(f, linear());
    }
    EXPECT_TRUE(f.device_valid(DeviceRole::head));
  }
  EXPECT_GT(lost, 30u);
  EXPECT_EQ(a.stats.device[2].lost_events, 1u);
  EXPECT_EQ(a.stats.device[2].recovered_events, 1u);
  EXPECT_EQ(a.frames.back().index, a.frames.size() - 1);  // no restart
}

TEST(Aligner, RejectsAndCountsBadSamplesWithoutStopping) {
  Aligner al;
  const Pose ok{Vec3(0, 1.6, 0), Quat::Identity()};
  EXPECT_EQ(al.push({1000, DeviceRole::head, ok}), PushResult::accepted);
  EXPECT_EQ(al.push({1000, DeviceRole::head, ok}), PushResult::rejected_duplicate);
  EXPECT_EQ(al.push({900, DeviceRole::head, ok}), PushResult::rejected_out_of_order);
  Pose nan = ok;
  nan.position.y() = std::nan("");
  EXPECT_EQ(al.push({2000, DeviceRole::head, nan}), PushResult::rejected_non_finite);
  Pose inf = ok;
  inf.orientation.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(al.push({2000, DeviceRole::head, inf}), PushResult::rejected_non_finite);
  Pose far = ok;
  far.position.x() = 1e300;  // finite, but squared in the features it is not
  EXPECT_EQ(al.push({2000, DeviceRole::head, far}), PushResult::rejected_non_finite);
  Pose scaled = ok;
  scaled.orientation.coeffs() *= 1.005;
  EXPECT_EQ(al.push({3000, DeviceRole::head, scaled}), PushResult::renormalised);
  DeviceSample newest;
  ASSERT_TRUE(al.newest(DeviceRole::head, newest));
  EXPECT_NEAR(newest.pose.orientation.norm(), 1.0, 1e-12);
  Pose bad = ok;
  bad.orientation.coeffs() *= 1.2;
  EXPECT_EQ(al.push({4000, DeviceRole::head, bad}), PushResult::rejected_quaternion);
  Pose zero = ok;
  zero.orientation.coeffs().setZero();
  EXPECT_EQ(al.push({4000, DeviceRole::head, zero}), PushResult::rejected_quaternion);
  const DeviceInputStats& s = al.stats().device[0];
  EXPECT_EQ(s.accepted, 2u);
  EXPECT_EQ(s.renormalised, 1u);
  EXPECT_EQ(s.rejected_duplicate, 1u);
  EXPECT_EQ(s.rejected_out_of_order, 1u);
  EXPECT_EQ(s.rejected_non_finite, 3u);
  EXPECT_EQ(s.rejected_quaternion, 2u);
}

// Timestamps near the int64 limits: the clock-jump test once overflowed (undefined
// behaviour, caught by UBSan); now a jump across the whole range is a jump.
TEST(Aligner, TimestampsAtTheInt64LimitsAreJumpsNotOverflows) {
  Aligner al;
  const Pose ok{Vec3(0, 1.6, 0), Quat::Identity()};
  constexpr TimeNs kMax = std::numeric_limits<TimeNs>::max();
  constexpr TimeNs kMin = std::numeric_limits<TimeNs>::min();
  EXPECT_EQ(al.push({kMax - 10, DeviceRole::head, ok}), PushResult::accepted);
  EXPECT_EQ(al.push({kMax, DeviceRole::head, ok}), PushResult::accepted);
  EXPECT_EQ(al.push({kMin, DeviceRole::head, ok}), PushResult::accepted_after_reset);
  EXPECT_EQ(al.push({kMax, DeviceRole::left_hand, ok}), PushResult::accepted_after_reset);
  EXPECT_EQ(al.stats().clock_jumps, 2u);
}

TEST(Aligner, ClockJumpsResetTheBufferAndTicksResume) {
  const auto traj = linear();
  auto before = testing::sample_devices(traj, testing::typical_timing(), 1.0);
  auto after = testing::sample_devices(traj, testing::typical_timing(), 1.0);
  for (auto& s : after) s.t_ns += 50 * kNsPerSecond;  // the clock leaps 50 s ahead
  std::vector<DeviceSample> all = before;
  all.insert(all.end(), after.begin(), after.end());
  auto a = testing::align_offline(all, kConfig60);
  EXPECT_EQ(a.stats.clock_jumps, 1u);
  std::size_t restarts = 0;
  for (const auto& f : a.frames) restarts += f.index == 0;
  EXPECT_EQ(restarts, 2u);
  EXPECT_GT(a.frames.back().t_ns, 50 * kNsPerSecond);

  // Backwards: the clock goes 20 s back in time.
  for (auto& s : after) s.t_ns -= 70 * kNsPerSecond;
  all = before;
  all.insert(all.end(), after.begin(), after.end());
  a = testing::align_offline(all, kConfig60);
  EXPECT_EQ(a.stats.clock_jumps, 1u);
  EXPECT_LT(a.frames.back().t_ns, 0);
}

// Live replay: samples arrive at their timestamps; ticks are polled at every arrival
// and, for the extrapolating policy, by a timer at every tick instant.
struct LiveRun {
  std::vector<AlignedFrame> frames;
  std::vector<TimeNs> latency;
};

LiveRun replay_live(const std::vector<DeviceSample>& samples, AlignerConfig config, bool timer) {
  Aligner al(config);
  LiveRun run;
  AlignedFrame f;
  const auto poll = [&](TimeNs now) {
    while (al.next_tick(now, f)) {
      run.frames.push_back(f);
      run.latency.push_back(now - f.t_ns);
    }
  };
  for (const auto& s : samples) {
    if (timer) {
      while (al.has_grid() && al.next_tick_time() <= s.t_ns) {
        const TimeNs tick = al.next_tick_time();
        const std::size_t before = run.frames.size();
        poll(tick);
        if (run.frames.size() == before) break;
      }
    }
    al.push(s);
    poll(s.t_ns);
  }
  return run;
}

TEST(LiveAlignment, WaitPolicyLatencyIsBoundedBySlowestDevicePeriod) {
  const auto samples = testing::sample_devices(linear(), testing::typical_timing(), 3.0);
  const auto run = replay_live(samples, kConfig60, false);
  ASSERT_GT(run.frames.size(), 150u);
  TimeNs worst = 0;
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    expect_exact(run.frames[i], linear());
    worst = std::max(worst, run.latency[i]);
  }
  EXPECT_LE(worst, std::llround(1e9 / 60.0));  // one period of the 60 Hz controllers
  EXPECT_GT(worst, 0);
}

TEST(LiveAlignment, ExtrapolatePolicyEmitsOnTimeAndIsExactForLinearMotion) {
  const auto samples = testing::sample_devices(linear(), testing::typical_timing(), 3.0);
  AlignerConfig config = kConfig60;
  config.policy = LatePolicy::extrapolate;
  const auto run = replay_live(samples, config, true);
  ASSERT_GT(run.frames.size(), 150u);
  std::size_t extrapolated = 0;
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    EXPECT_EQ(run.latency[i], 0) << i;
    for (auto st : run.frames[i].state) extrapolated += st == DeviceState::extrapolated;
    // Until a device has two samples, extrapolation can only hold its first one.
    if (run.frames[i].t_ns > 50'000'000) expect_exact(run.frames[i], linear());
  }
  EXPECT_GT(extrapolated, 100u);
}

TEST(LiveAlignment, SilentDeviceIsLostThenRecoversWithoutARestart) {
  auto samples = testing::sample_devices(linear(), testing::typical_timing(), 4.0);
  std::erase_if(samples, [](const DeviceSample& s) {
    const double t = ns_to_seconds(s.t_ns);
    return s.device == DeviceRole::head && t > 1.5 && t < 2.5;
  });
  const auto run = replay_live(samples, kConfig60, false);
  bool saw_lost = false;
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const double t = ns_to_seconds(run.frames[i].t_ns);
    EXPECT_EQ(run.frames[i].index, i);
    if (!run.frames[i].device_valid(DeviceRole::head)) {
      saw_lost = true;
      EXPECT_GT(t, 1.48);  // after the head's last sample before the silence
      EXPECT_LT(t, 2.5);
      // While lost the head holds its last pose; the hands keep tracking.
      EXPECT_TRUE(run.frames[i].device_valid(DeviceRole::left_hand));
    }
    if (t > 2.6) {
      EXPECT_TRUE(run.frames[i].valid()) << t;
    }
  }
  EXPECT_TRUE(saw_lost);
  EXPECT_GT(ns_to_seconds(run.frames.back().t_ns), 3.9);
}

TEST(LiveAlignment, EveryDeviceSilentGivesLostTicksAtTheirOwnTimeNeverAhead) {
  // Every device stops (a bridge that quits): ticks go on, lost, one per period as the
  // clock reaches them, and none is ever due after `now`.
  for (const LatePolicy policy : {LatePolicy::wait, LatePolicy::extrapolate}) {
    AlignerConfig config = kConfig60;
    config.policy = policy;
    Aligner al(config);
    for (const auto& s : testing::sample_devices(linear(), testing::typical_timing(), 1.0)) al.push(s);
    AlignedFrame f;
    const TimeNs period = std::llround(1e9 / 60.0);
    std::size_t lost = 0;
    for (TimeNs now = kNsPerSecond; now < 3 * kNsPerSecond; now += period / 2) {
      std::size_t this_poll = 0;
      while (al.next_tick(now, f)) {
        ASSERT_LE(f.t_ns, now);
        ASSERT_LT(++this_poll, 200u) << "ticks ran ahead of the clock";
        if (!f.device_valid(DeviceRole::head) && !f.device_valid(DeviceRole::left_hand)) ++lost;
      }
    }
    EXPECT_GT(lost, 60u) << static_cast<int>(policy);  // the last ~1.5 s, lost
    EXPECT_LE(al.next_tick_time(), 3 * kNsPerSecond + period);
  }
}

}  // namespace
}  // namespace sparsebody
