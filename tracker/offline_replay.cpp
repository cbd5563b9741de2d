#include "tracker/offline_replay.hpp"

#include <array>
#include <deque>

namespace sparsebody {
namespace {

// True when every device has a sample at or after t in the current segment.
bool covered(const BodyTracker& tracker, TimeNs t) {
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    DeviceSample newest;
    if (!tracker.newest(static_cast<DeviceRole>(d), newest) || newest.t_ns < t) return false;
  }
  return true;
}

}  // namespace

Result<OfflineSummary> replay_offline(BodyTracker& tracker, DeviceSource& source,
                                      const TickSink& on_tick, const std::atomic<bool>* stop) {
  if (tracker.align_config().policy != LatePolicy::wait)
    return Error{"the offline rule needs a tracker with the wait policy"};
  if (!source.replays_to_end())
    return Error{source.info().name + ": a looping or real-time source cannot be replayed "
                                      "offline; play it as fast as possible, once"};
  OfflineSummary summary;
  std::deque<TrackerTick> held;  // ticks not (yet) covered by every device
  const auto release_covered = [&] {
    while (!held.empty() && covered(tracker, held.front().devices.t_ns)) {
      on_tick(held.front());
      ++summary.ticks;
      held.pop_front();
    }
  };
  std::array<DeviceSample, 256> batch;
  TrackerTick tick;
  while (!source.finished() && !(stop && stop->load(std::memory_order_relaxed))) {
    const std::size_t n = source.read(kEndOfTime, batch);
    if (n == 0) break;
    for (std::size_t i = 0; i < n; ++i) {
      const PushResult r = tracker.push(batch[i]);
      if (r == PushResult::accepted_after_reset) held.clear();  // the segment ended
      if (!is_accepted(r)) continue;
      release_covered();
      while (tracker.poll(tracker.latest_time(), tick)) {
        held.push_back(tick);
        release_covered();
      }
    }
  }
  summary.stats = tracker.stats();
  summary.stats.ticks = summary.ticks;
  return summary;
}

Result<Calibration> calibrate_offline(DeviceSource& source, double rate_hz) {
  TrackerOptions options;
  options.rate_hz = rate_hz;
  auto tracker = BodyTracker::create(nullptr, options);
  if (!tracker) return tracker.error();
  if (auto r = replay_offline(tracker.value(), source, [](const TrackerTick&) {}); !r)
    return r.error();
  return tracker.value().calibrate();
}

}  // namespace sparsebody
