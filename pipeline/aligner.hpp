// Timestamp alignment: device samples at their own rates, phases and clocks in; ticks on
// the model's grid out, each device lerped/slerped between the samples that bracket the
// tick. docs/alignment.md states the rules exactly.
//
// Real-time safe: fixed-size rings, no allocation, no exceptions, no locks. One thread
// pushes samples and pulls ticks (the daemon's pipeline thread).
#pragma once

#include "core/device_sample.hpp"
#include "pipeline/aligned_frame.hpp"
#include "pipeline/aligner_config.hpp"
#include "pipeline/input_stats.hpp"
#include "pipeline/sample_ring.hpp"

namespace sparsebody {

enum class PushResult {
  accepted,
  renormalised,          // accepted after repairing a slightly non-unit quaternion
  accepted_after_reset,  // a clock jump: everything before it was discarded
  rejected_non_finite,
  rejected_quaternion,
  rejected_out_of_order,
  rejected_duplicate,
};

inline bool is_accepted(PushResult r) {
  return r == PushResult::accepted || r == PushResult::renormalised ||
         r == PushResult::accepted_after_reset;
}

class Aligner {
 public:
  static constexpr std::size_t kRingCapacity = 256;

  explicit Aligner(const AlignerConfig& config = {});

  PushResult push(const DeviceSample& sample);

  // Produces the next tick if it can be produced at time `now` (same clock as the
  // samples); call until it returns false. With LatePolicy::wait the tick waits for
  // every device to report at or after it, or to be lost (silent past lost_after_ns at
  // `now`). With LatePolicy::extrapolate a tick is due once `now` reaches it.
  bool next_tick(TimeNs now, AlignedFrame& out);

  // Forget every sample and restart the tick grid (also done on a clock jump).
  void reset();

  const InputStats& stats() const { return stats_; }
  const AlignerConfig& config() const { return config_; }
  bool has_grid() const { return has_grid_; }
  TimeNs next_tick_time() const { return tick_time(tick_index_); }
  TimeNs latest_time() const { return latest_; }
  // Newest accepted sample of a device since the last reset (false if none).
  bool newest(DeviceRole role, DeviceSample& out) const;

 private:
  TimeNs tick_time(std::uint64_t k) const;

  AlignerConfig config_;
  std::array<SampleRing<kRingCapacity>, kDeviceCount> rings_;
  std::array<bool, kDeviceCount> lost_{};
  std::array<Pose, kDeviceCount> held_;  // last valid pose, shown while lost
  std::array<bool, kDeviceCount> has_held_{};
  InputStats stats_;
  bool has_grid_ = false;
  TimeNs grid_start_ = 0;
  std::uint64_t tick_index_ = 0;
  TimeNs latest_ = 0;
  bool any_sample_ = false;
};

}  // namespace sparsebody
