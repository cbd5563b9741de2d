// The streaming path from device samples to full-body poses, tick by tick: what the daemon
// runs, and what every offline replay, the evaluation and the dataset export go through.
// It owns the aligner (pipeline/aligner.hpp), the feature extractor, the body stream of
// its model (model/body_stream.hpp), the calibration and the input counters.
//
//   push(sample)  every sample a source hands over (drivers/device_source.hpp)
//   poll(now, t)  the next tick due at `now`, if any: call until it returns false
//
// One thread calls both; sources hand their samples over through their own bounded queues.
// Both are real-time safe: no allocation, no locks, no exceptions. Without a model
// (features only) ticks carry the aligned devices and the features but no body.
#pragma once

#include <memory>
#include <optional>

#include "core/result.hpp"
#include "drivers/device_source.hpp"
#include "model/body_stream.hpp"
#include "pipeline/aligner.hpp"
#include "pipeline/calibration.hpp"
#include "pipeline/features.hpp"

namespace sparsebody {

struct TrackerOptions {
  // rate_hz: unset is the model's rate (kModelRateHz without a model); a model refuses any
  // other. The late-device policy and thresholds are the aligner's.
  std::optional<double> rate_hz;
  AlignerConfig align;
  // Features only: which velocities to compute (a model decides for itself).
  VelocitySource velocity = VelocitySource::world;
  Skeleton skeleton = Skeleton::standard();
  int embedding_cadence = 0;  // 0: the model's
};

struct TrackerTick {
  AlignedFrame devices;  // tick instant and number, each device's pose there and its state
  FeatureFrame features;
  BodyPose body;          // body.valid: every device was tracked this tick
  bool has_body = false;  // false for a tracker without a model
  std::uint64_t stream = 0;  // 1, 2, ...: a clock jump or reset() begins a new stream
  TimeNs due_ns = 0;         // the `now` of the poll that produced it
  TimeNs compute_ns = 0;     // monotonic time spent on it in poll
};

class BodyTracker {
 public:
  // An Error for a rate the model was not trained at, or a rate out of range.
  static Result<BodyTracker> create(std::shared_ptr<const BodyModel> model,
                                    const TrackerOptions& options = {});

  PushResult push(const DeviceSample& sample) noexcept;
  // The samples `source` has due at `now`, pushed in order, at most Aligner::kRingCapacity
  // per call (poll between calls); returns how many. For live and real-time sources.
  // `earliest`, if given, is lowered to the oldest timestamp handed over.
  std::size_t push_from(DeviceSource& source, TimeNs now, TimeNs* earliest = nullptr) noexcept;
  bool poll(TimeNs now, TrackerTick& out) noexcept;
  // Forget every sample and the body's history; the next tick starts a new stream.
  void reset() noexcept;

  const InputStats& stats() const { return aligner_.stats(); }
  const AlignerConfig& align_config() const { return aligner_.config(); }
  double rate_hz() const { return aligner_.config().rate_hz; }
  VelocitySource velocity_source() const { return velocity_; }
  // The newest accepted sample of a device since the last restart (false if none).
  bool newest(DeviceRole role, DeviceSample& out) const { return aligner_.newest(role, out); }
  TimeNs latest_time() const { return aligner_.latest_time(); }

  // Null without a model.
  const BodyModel* model() const { return stream_ ? &stream_->model() : nullptr; }
  const BodyStream* body_stream() const { return stream_ ? &*stream_ : nullptr; }
  void set_embedding_cadence(int ticks) noexcept;

  // Calibration: every tick feeds the estimator; calibrate() measures from what it has
  // seen since the last restart_calibration() and, when that succeeds, applies it.
  void restart_calibration() noexcept { calibration_ = CalibrationEstimator{}; }
  const CalibrationEstimator& calibration_estimator() const { return calibration_; }
  Result<Calibration> calibrate();
  void set_skeleton(const Skeleton& s) noexcept;
  const Skeleton& skeleton() const { return skeleton_; }

 private:
  BodyTracker(std::optional<BodyStream> stream, const TrackerOptions& o, double rate,
              VelocitySource velocity);

  Aligner aligner_;
  FeatureExtractor features_;
  VelocitySource velocity_;
  std::optional<BodyStream> stream_;
  Skeleton skeleton_;
  CalibrationEstimator calibration_;
  std::uint64_t streams_ = 0;
};

}  // namespace sparsebody
