// The offline rule (docs/alignment.md) on a list of samples, for tests: the samples played
// through a tracker without a model by replay_offline, the way every offline command does.
#pragma once

#include <vector>

#include "drivers/recorded_source.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody::testing {

struct OfflineAlignment {
  std::vector<AlignedFrame> frames;
  std::vector<FeatureFrame> features;
  InputStats stats;
};

inline OfflineAlignment align_offline(const std::vector<DeviceSample>& samples,
                                      const AlignerConfig& config,
                                      VelocitySource velocity = VelocitySource::world) {
  TrackerOptions options;
  options.rate_hz = config.rate_hz;
  options.align = config;
  options.velocity = velocity;
  auto tracker = BodyTracker::create(nullptr, options);
  auto source = create_recorded_source({}, samples, Playback{});
  OfflineAlignment out;
  out.stats = replay_offline(tracker.value(), *source, [&](const TrackerTick& t) {
                out.frames.push_back(t.devices);
                out.features.push_back(t.features);
              }).value().stats;
  return out;
}

}  // namespace sparsebody::testing
