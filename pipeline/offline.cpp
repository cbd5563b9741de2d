#include "pipeline/offline.hpp"

#include <algorithm>
#include <limits>

namespace sparsebody {
namespace {

// Drops the trailing ticks of a segment that some device does not cover.
void trim_segment(std::vector<AlignedFrame>& frames, std::size_t segment_start,
                  const std::array<TimeNs, kDeviceCount>& last) {
  const TimeNs end = *std::min_element(last.begin(), last.end());
  while (frames.size() > segment_start && frames.back().t_ns > end) frames.pop_back();
}

}  // namespace

OfflineAlignment align_offline(std::span<const DeviceSample> samples, AlignerConfig config) {
  config.policy = LatePolicy::wait;
  Aligner aligner(config);
  OfflineAlignment out;
  std::size_t segment_start = 0;
  std::array<TimeNs, kDeviceCount> last{};
  last.fill(std::numeric_limits<TimeNs>::min());
  AlignedFrame frame;
  for (const DeviceSample& s : samples) {
    const PushResult r = aligner.push(s);
    if (r == PushResult::accepted_after_reset) {
      trim_segment(out.frames, segment_start, last);
      segment_start = out.frames.size();
      last.fill(std::numeric_limits<TimeNs>::min());
    }
    if (!is_accepted(r)) continue;
    last[index(s.device)] = s.t_ns;
    while (aligner.next_tick(aligner.latest_time(), frame)) out.frames.push_back(frame);
  }
  trim_segment(out.frames, segment_start, last);
  out.stats = aligner.stats();
  out.stats.ticks = out.frames.size();
  return out;
}

std::vector<FeatureFrame> compute_features(std::span<const AlignedFrame> frames,
                                           VelocitySource velocity) {
  std::vector<FeatureFrame> out(frames.size());
  FeatureExtractor extractor(velocity);
  for (std::size_t i = 0; i < frames.size(); ++i) extractor.compute(frames[i], out[i]);
  return out;
}

}  // namespace sparsebody
