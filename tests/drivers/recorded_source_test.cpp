#include "drivers/recorded_source.hpp"

#include <gtest/gtest.h>

namespace sparsebody {
namespace {

std::vector<DeviceSample> three_devices(int n, TimeNs period) {
  std::vector<DeviceSample> out;
  for (int k = 0; k < n; ++k)
    for (std::size_t d = 0; d < kDeviceCount; ++d)
      out.push_back({k * period + static_cast<TimeNs>(d) * 1000, static_cast<DeviceRole>(d), {}});
  return out;
}

std::vector<DeviceSample> read_all(DeviceSource& s, TimeNs now, std::size_t at_most = 1000) {
  std::vector<DeviceSample> buf(at_most);
  buf.resize(s.read(now, buf));
  return buf;
}

TEST(RecordedSource, AsFastAsPossibleHandsEverythingOverInOrderAndFinishes) {
  const auto samples = three_devices(10, 10'000'000);
  auto s = create_recorded_source({"test", "t", "", "", "", {}}, samples, Playback{});
  EXPECT_TRUE(s->info().roles[0] && s->info().roles[1] && s->info().roles[2]);
  const auto first = read_all(*s, 0, 7);  // `now` does not matter; the buffer size does
  EXPECT_EQ(first.size(), 7u);
  const auto rest = read_all(*s, 0);
  EXPECT_EQ(rest.size(), samples.size() - 7);
  EXPECT_EQ(rest.back().t_ns, samples.back().t_ns);
  EXPECT_TRUE(s->finished());
  EXPECT_EQ(read_all(*s, 0).size(), 0u);
  const SourceHealth h = s->health();
  EXPECT_TRUE(h.finished);
  EXPECT_EQ(h.roles[0].samples, 10u);
  EXPECT_NEAR(h.roles[0].rate_hz, 100.0, 1e-9);
}

TEST(RecordedSource, RealTimeMapsTheRecordingOntoTheClockFromTheFirstRead) {
  const auto samples = three_devices(10, 10'000'000);  // 100 Hz for 90 ms
  auto s = create_recorded_source({}, samples, Playback{Playback::Pace::real_time, 2.0, false});
  const TimeNs start = 5'000'000'000;
  const auto at_start = read_all(*s, start);
  ASSERT_EQ(at_start.size(), 1u);  // only the very first sample is due
  EXPECT_EQ(at_start[0].t_ns, start);
  // At twice the speed, the recording's 20 ms are 10 ms of the clock.
  const auto later = read_all(*s, start + 10'000'000);
  ASSERT_FALSE(later.empty());
  EXPECT_EQ(later.back().t_ns, start + 10'000'000);
  for (const auto& x : later) EXPECT_LE(x.t_ns, start + 10'000'000);
  EXPECT_FALSE(s->finished());
  read_all(*s, start + 1'000'000'000);
  EXPECT_TRUE(s->finished());
}

TEST(RecordedSource, LoopingKeepsEveryDevicesTimeIncreasing) {
  const auto samples = three_devices(5, 10'000'000);
  auto s = create_recorded_source({}, samples, Playback{Playback::Pace::as_fast_as_possible, 1.0, true});
  const auto out = read_all(*s, kEndOfTime, samples.size() * 3);
  ASSERT_EQ(out.size(), samples.size() * 3);
  EXPECT_FALSE(s->finished());
  std::array<TimeNs, kDeviceCount> last{};
  last.fill(-1);
  for (const auto& x : out) {
    EXPECT_GT(x.t_ns, last[index(x.device)]);
    last[index(x.device)] = x.t_ns;
  }
}

TEST(RecordedSource, AnEmptyRecordingIsFinishedAtOnce) {
  auto s = create_recorded_source({}, {}, Playback{Playback::Pace::real_time, 1.0, true});
  EXPECT_TRUE(s->finished());
  EXPECT_EQ(read_all(*s, 0).size(), 0u);
}

}  // namespace
}  // namespace sparsebody
