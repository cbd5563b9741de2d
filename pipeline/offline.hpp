// Offline alignment of a whole recording (device logs, captures): the exact rule other
// tools check against (docs/alignment.md). Ticks start at the first instant all three
// devices have a sample, step by 1/rate from there, and end at the last tick all three
// devices cover. A clock jump ends one such segment and starts another.
#pragma once

#include <span>
#include <vector>

#include "pipeline/aligner.hpp"
#include "pipeline/features.hpp"

namespace sparsebody {

struct OfflineAlignment {
  std::vector<AlignedFrame> frames;
  InputStats stats;
};

// Samples are taken in the given order (a log's order); policy is forced to wait.
OfflineAlignment align_offline(std::span<const DeviceSample> samples, AlignerConfig config);

std::vector<FeatureFrame> compute_features(std::span<const AlignedFrame> frames,
                                           VelocitySource velocity = VelocitySource::world);

}  // namespace sparsebody
