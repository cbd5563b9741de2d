// The streaming path from device samples to full-body poses, tick by tick, exactly as the
// daemon runs it: timestamp alignment to the model's rate, features, the network.
//
//   auto tracker = Tracker::create(model, settings);   // Result<Tracker>
//   tracker->push(sample);                             // every sample, as it arrives
//   while (tracker->poll(now_ns, body)) use(body);     // the ticks due at now_ns
//
// One thread calls push and poll (several trackers can run on several threads); both are
// real-time safe: they allocate nothing, take no locks and throw nothing.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "sparsebody/body.hpp"
#include "sparsebody/export.hpp"
#include "sparsebody/model.hpp"
#include "sparsebody/result.hpp"
#include "sparsebody/sample.hpp"

namespace sparsebody::api {

struct TrackerSettings {
  // The user's body: the standard one, one scaled to their height, or a calibration's.
  Skeleton skeleton = Skeleton::standard();
  // What a tick does when a device has not yet reported at or after it: wait for the
  // sample (every tick interpolated; offline replays and tests), or emit on time and
  // extrapolate the device up to max_extrapolation_ms (live use: lower latency).
  enum class Timing : std::uint8_t { wait_for_samples, extrapolate };
  Timing timing = Timing::wait_for_samples;
  double max_extrapolation_ms = 20.0;  // 0 to 1000
  double lost_after_ms = 250.0;        // a device silent this long is lost; 1 to 10000
};

// What push() did with a sample. Bad samples are refused and counted, never fatal.
enum class PushResult : std::uint8_t {
  accepted,
  repaired,                   // accepted after renormalising a slightly non-unit quaternion
  accepted_after_clock_jump,  // its time jumped by a second or more: a new stream began
  rejected_non_finite,        // NaN or infinity in the pose, or a position beyond 10 km
  rejected_quaternion,        // a rotation far from unit length
  rejected_out_of_order,      // older than the device's previous sample
  rejected_duplicate,         // the same time as the device's previous sample
  rejected_device,            // not one of the three devices
};

constexpr bool is_accepted(PushResult r) noexcept {
  return r == PushResult::accepted || r == PushResult::repaired ||
         r == PushResult::accepted_after_clock_jump;
}

struct DeviceCounts {
  std::uint64_t accepted = 0;  // including repaired
  std::uint64_t repaired = 0;
  std::uint64_t rejected = 0;  // every rejected_* above
  std::uint64_t lost = 0;      // times the device went silent past lost_after_ms
  std::uint64_t extrapolated_ticks = 0;
};

struct TrackerCounts {
  std::array<DeviceCounts, kDeviceCount> devices{};
  std::uint64_t rejected_device = 0;  // samples naming no device
  std::uint64_t clock_jumps = 0;
  std::uint64_t ticks = 0;
};

class SPARSEBODY_API Tracker {
 public:
  // An Error for settings out of range.
  static Result<Tracker> create(const Model& model, const TrackerSettings& settings = {});

  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;
  ~Tracker();

  PushResult push(const Sample& sample) noexcept;
  // The next tick due at `now_ns` (the samples' clock) into `out`; false when none is due.
  // Call until it returns false.
  bool poll(std::int64_t now_ns, Body& out) noexcept;
  // Forgets every sample and the body's history; the next tick begins a new stream.
  void reset() noexcept;

  TrackerCounts counts() const noexcept;
  double rate_hz() const noexcept;
  const Skeleton& skeleton() const noexcept;
  // Measures the user (height, arm span, so the skeleton's proportions) from every tick
  // since the tracker was created or last reset, and applies it. An Error, and the
  // skeleton unchanged, when what it saw does not allow it (too short, nobody standing).
  Result<Skeleton> calibrate();

 private:
  struct Impl;
  explicit Tracker(std::unique_ptr<Impl> impl) noexcept;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sparsebody::api
