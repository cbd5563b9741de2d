// A finite source (a device log, simulated devices) run through a tracker as fast as
// possible, by the offline rule of docs/alignment.md: ticks start at the first instant all
// three devices have a sample, step by 1/rate from there, and end at the last tick all
// three devices cover; a clock jump ends one such segment and starts another. Each tick is
// polled at the time of the newest sample, with the tracker's own (wait) policy; a tick
// beyond some device's last sample is held back until that device reports again in the
// same segment, and dropped if it never does, so what the caller sees is exactly the
// segments' covered ticks.
#pragma once

#include <atomic>
#include <functional>

#include "tracker/body_tracker.hpp"

namespace sparsebody {

struct OfflineSummary {
  std::size_t ticks = 0;  // handed to the caller
  InputStats stats;       // the tracker's input counters; stats.ticks == ticks
};

using TickSink = std::function<void(const TrackerTick&)>;

// An Error, before anything runs, for a tracker whose policy is not `wait` or a source that
// does not replay to its end as fast as possible (DeviceSource::replays_to_end). `stop`, if
// given, ends the replay early (within one batch of samples) once it is true.
Result<OfflineSummary> replay_offline(BodyTracker& tracker, DeviceSource& source,
                                      const TickSink& on_tick,
                                      const std::atomic<bool>* stop = nullptr);

// A finite source replayed through a tracker without a model at `rate_hz`, then calibrated
// on its ticks (what `calibrate` and `replay --log` measure the user from).
Result<Calibration> calibrate_offline(DeviceSource& source, double rate_hz);

}  // namespace sparsebody
