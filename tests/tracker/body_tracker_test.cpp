#include "tracker/body_tracker.hpp"

#include <gtest/gtest.h>

#include "drivers/recorded_source.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "mocap/demo_motion.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody {
namespace {

std::shared_ptr<const BodyModel> parity_model(const char* name) {
  auto m = BodyModel::load(std::string(SPARSEBODY_SOURCE_DIR) + "/model/testdata/parity_" + name +
                           ".safetensors");
  EXPECT_TRUE(m.ok()) << m.error().message;
  return m.value();
}

std::vector<DeviceSample> demo_samples(double seconds, std::uint64_t seed = 1) {
  SimulatorSettings s = default_simulator_settings();
  s.seed = seed;
  return simulate_devices(make_demo_motion(seconds, 60.0), s);
}

std::vector<TrackerTick> replay(BodyTracker& tracker, const std::vector<DeviceSample>& samples) {
  auto source = create_recorded_source({}, samples, Playback{});
  std::vector<TrackerTick> ticks;
  EXPECT_TRUE(replay_offline(tracker, *source, [&](const TrackerTick& t) { ticks.push_back(t); }));
  return ticks;
}

void expect_same_bodies(const std::vector<TrackerTick>& a, const std::vector<TrackerTick>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < kJointCount; ++j)
      ASSERT_EQ(a[i].body.world[j].position, b[i].body.world[j].position) << i << " " << j;
}

TEST(BodyTracker, OneModelServesSeveralStreamsIndependently) {
  const auto model = parity_model("sparsebody");
  const auto walk = demo_samples(3.0, 1), other = demo_samples(3.0, 2);
  auto alone = BodyTracker::create(model);
  const auto expected = replay(alone.value(), walk);
  ASSERT_GT(expected.size(), 60u);
  // Two trackers on the same model, fed interleaved: each gives what it gives alone.
  auto a = BodyTracker::create(model), b = BodyTracker::create(model);
  auto sa = create_recorded_source({}, walk, Playback{});
  auto sb = create_recorded_source({}, other, Playback{});
  std::vector<TrackerTick> got;
  std::vector<TrackerTick> ignored;
  // replay_offline runs one source to its end, so interleave by hand, tick by tick.
  TrackerTick t;
  DeviceSample s;
  while (!sa->finished() || !sb->finished()) {
    if (sa->read(kEndOfTime, std::span(&s, 1)) == 1 && is_accepted(a.value().push(s)))
      while (a.value().poll(a.value().latest_time(), t)) got.push_back(t);
    if (sb->read(kEndOfTime, std::span(&s, 1)) == 1 && is_accepted(b.value().push(s)))
      while (b.value().poll(b.value().latest_time(), t)) ignored.push_back(t);
  }
  got.resize(expected.size());  // the offline rule's trailing trim aside, identical
  expect_same_bodies(got, expected);
}

TEST(BodyTracker, AClockJumpStartsANewStreamFromScratch) {
  const auto model = parity_model("lstm");
  const auto take = demo_samples(2.0);
  std::vector<DeviceSample> twice = take;
  for (DeviceSample s : take) {
    s.t_ns += 100 * kNsPerSecond;  // the clock leaps 100 s ahead
    twice.push_back(s);
  }
  auto tracker = BodyTracker::create(model);
  const auto ticks = replay(tracker.value(), twice);
  auto fresh = BodyTracker::create(model);
  const auto once = replay(fresh.value(), take);
  ASSERT_EQ(ticks.size(), 2 * once.size());
  EXPECT_EQ(tracker.value().stats().clock_jumps, 1u);
  // The second stream's bodies are exactly a fresh tracker's on the same data.
  const std::vector<TrackerTick> second(ticks.begin() + static_cast<long>(once.size()), ticks.end());
  EXPECT_EQ(second.front().devices.index, 0u);
  EXPECT_EQ(second.front().stream, ticks.front().stream + 1);
  for (std::size_t i = 0; i < once.size(); ++i)
    for (std::size_t j = 0; j < kJointCount; ++j)
      ASSERT_EQ(second[i].body.local_rotations[j].coeffs(), once[i].body.local_rotations[j].coeffs());
}

TEST(BodyTracker, OfflineReplayDropsTicksBeyondADevicesLastSample) {
  // The right hand stops a second before the others: the ticks after its last sample
  // are not covered by all three devices and never reach the caller.
  auto samples = demo_samples(4.0);
  TimeNs end = 0;
  for (const auto& s : samples) end = std::max(end, s.t_ns);
  std::erase_if(samples, [&](const DeviceSample& s) {
    return s.device == DeviceRole::right_hand && s.t_ns > end - kNsPerSecond;
  });
  TimeNs right_last = 0;
  for (const auto& s : samples)
    if (s.device == DeviceRole::right_hand) right_last = std::max(right_last, s.t_ns);
  auto tracker = BodyTracker::create(nullptr);
  const auto ticks = replay(tracker.value(), samples);
  ASSERT_FALSE(ticks.empty());
  EXPECT_LE(ticks.back().devices.t_ns, right_last);
  EXPECT_GT(ticks.back().devices.t_ns, right_last - period_ns(kModelRateHz));
  // The tracker itself did produce the later ticks (the right hand was declared lost).
  EXPECT_GT(tracker.value().stats().ticks, ticks.size());
}

TEST(BodyTracker, AResetGivesWhatAFreshTrackerGives) {
  const auto model = parity_model("sparsebody");
  const auto take = demo_samples(2.0);
  auto fresh = BodyTracker::create(model);
  const auto expected = replay(fresh.value(), take);
  auto used = BodyTracker::create(model);
  replay(used.value(), demo_samples(3.0, 7));
  used.value().reset();
  expect_same_bodies(replay(used.value(), take), expected);
}

TEST(BodyTracker, OfflineReplayRefusesWhatWouldBreakItsRule) {
  TrackerOptions live;
  live.align.policy = LatePolicy::extrapolate;
  auto extrapolating = BodyTracker::create(nullptr, live);
  auto once = create_recorded_source({}, demo_samples(1.0), Playback{});
  EXPECT_FALSE(replay_offline(extrapolating.value(), *once, [](const TrackerTick&) {}).ok());
  auto tracker = BodyTracker::create(nullptr);
  for (const Playback p : {Playback{Playback::Pace::as_fast_as_possible, 1.0, true},
                           Playback{Playback::Pace::real_time, 1.0, false}}) {
    auto source = create_recorded_source({}, demo_samples(1.0), p);
    const auto r = replay_offline(tracker.value(), *source, [](const TrackerTick&) {});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("offline"), std::string::npos) << r.error().message;
  }
}

TEST(BodyTracker, PushFromHandsOverAtMostOneRingPerCall) {
  auto tracker = BodyTracker::create(nullptr);
  auto endless = create_recorded_source({}, demo_samples(1.0),
                                        Playback{Playback::Pace::as_fast_as_possible, 1.0, true});
  EXPECT_LE(tracker.value().push_from(*endless, kEndOfTime), Aligner::kRingCapacity);
  EXPECT_EQ(tracker.value().stats().device[0].overflow_dropped, 0u);
}

TEST(BodyTracker, RunsAtItsModelsRateAndRefusesAnother) {
  const auto model = parity_model("avatarposer");
  auto tracker = BodyTracker::create(model);
  ASSERT_TRUE(tracker.ok());
  EXPECT_EQ(tracker.value().rate_hz(), model->info().rate_hz);
  TrackerOptions o;
  o.rate_hz = 60.0;
  auto wrong = BodyTracker::create(model, o);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("30"), std::string::npos) << wrong.error().message;
  for (double bad : {0.0, -5.0, 1e-300, 1e9, std::numeric_limits<double>::quiet_NaN()}) {
    o.rate_hz = bad;
    EXPECT_FALSE(BodyTracker::create(nullptr, o).ok()) << bad;
  }
}

TEST(BodyTracker, CalibratesOnWhatItTrackedAndAppliesIt) {
  auto tracker = BodyTracker::create(parity_model("lstm"));
  EXPECT_FALSE(tracker.value().calibrate().ok());  // nothing seen yet
  replay(tracker.value(), demo_samples(4.0));
  auto c = tracker.value().calibrate();
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(tracker.value().skeleton().offsets, c.value().skeleton.offsets);
  EXPECT_EQ(tracker.value().body_stream()->skeleton().offsets, c.value().skeleton.offsets);
  tracker.value().restart_calibration();
  EXPECT_EQ(tracker.value().calibration_estimator().frames(), 0u);
}

TEST(BodyTracker, LivePollingWithTheDemoSourceInRealTime) {
  // A real-time source hands over only what is due; the tracker's ticks follow the clock.
  auto source = create_simulated_source(make_demo_motion(2.0, 60.0), default_simulator_settings(),
                                        Playback{Playback::Pace::real_time, 1.0, false});
  auto tracker = BodyTracker::create(parity_model("lstm"));
  TrackerTick tick;
  std::size_t ticks = 0;
  TimeNs now = 1'000'000'000;
  for (int step = 0; step < 600 && !source->finished(); ++step, now += 5'000'000) {
    tracker.value().push_from(*source, now);
    while (tracker.value().poll(now, tick)) {
      EXPECT_LE(tick.devices.t_ns, now);
      EXPECT_TRUE(tick.has_body);
      ++ticks;
    }
  }
  EXPECT_TRUE(source->finished());  // 2 s of recording in 2 s of the (simulated) clock
  EXPECT_GT(ticks, 50u);
}

}  // namespace
}  // namespace sparsebody
