// A source that plays a recorded sequence of samples: the base of every replay (device
// logs, simulated devices, later USB captures). As fast as possible it hands over every
// sample in order with its own timestamp; in real time it maps the recording onto the
// monotonic clock from the first read on (at `speed` recording seconds per second) and
// hands a sample over once it is due. Looping starts the recording again, shifted so that
// time keeps increasing.
#pragma once

#include <memory>
#include <vector>

#include "drivers/device_source.hpp"

namespace sparsebody {

struct Playback {
  enum class Pace { as_fast_as_possible, real_time };
  Pace pace = Pace::as_fast_as_possible;
  double speed = 1.0;  // real time only; must be > 0
  bool loop = false;
};

// `samples` in recorded order (each device's timestamps increasing, as a log or the
// simulator gives them); `info.roles` is filled in from them.
std::unique_ptr<DeviceSource> create_recorded_source(SourceInfo info,
                                                     std::vector<DeviceSample> samples,
                                                     const Playback& playback);

}  // namespace sparsebody
