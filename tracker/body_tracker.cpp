#include "tracker/body_tracker.hpp"

#include <array>
#include <cmath>
#include <string>

namespace sparsebody {

Result<BodyTracker> BodyTracker::create(std::shared_ptr<const BodyModel> model,
                                        const TrackerOptions& o) {
  const double model_rate = model ? model->info().rate_hz : kModelRateHz;
  const double rate = o.rate_hz.value_or(model_rate);
  if (!std::isfinite(rate) || rate < 1.0 || rate > 1000.0)
    return Error{"tick rate " + std::to_string(rate) + " Hz is outside 1-1000 Hz"};
  if (model && std::abs(rate - model_rate) > 1e-9)
    return Error{std::string(to_string(model->info().kind)) + " model " + model->info().source +
                 " runs at " + std::to_string(model_rate) + " Hz, not " + std::to_string(rate) +
                 " Hz; leave the rate unset or match it"};
  const VelocitySource velocity = model ? model->info().velocity_source : o.velocity;
  std::optional<BodyStream> stream;
  if (model) {
    stream.emplace(std::move(model), o.skeleton);
    stream->set_embedding_cadence(o.embedding_cadence);
  }
  return BodyTracker(std::move(stream), o, rate, velocity);
}

BodyTracker::BodyTracker(std::optional<BodyStream> stream, const TrackerOptions& o, double rate,
                         VelocitySource velocity)
    : aligner_([&] {
        AlignerConfig c = o.align;
        c.rate_hz = rate;
        return c;
      }()),
      features_(velocity),
      velocity_(velocity),
      stream_(std::move(stream)),
      skeleton_(o.skeleton) {}

PushResult BodyTracker::push(const DeviceSample& sample) noexcept {
  return aligner_.push(sample);
}

std::size_t BodyTracker::push_from(DeviceSource& source, TimeNs now, TimeNs* earliest) noexcept {
  std::array<DeviceSample, 64> batch;
  std::size_t total = 0;
  // At most one ring's worth per call: a source that always has more (a looping replay
  // read as fast as possible) must not hold the caller, nor overflow the aligner's rings
  // before the caller polls.
  while (total + batch.size() <= Aligner::kRingCapacity) {
    const std::size_t n = source.read(now, batch);
    for (std::size_t i = 0; i < n; ++i) {
      aligner_.push(batch[i]);
      if (earliest && batch[i].t_ns < *earliest) *earliest = batch[i].t_ns;
    }
    total += n;
    if (n < batch.size()) break;
  }
  return total;
}

bool BodyTracker::poll(TimeNs now, TrackerTick& out) noexcept {
  const TimeNs t0 = monotonic_now();
  if (!aligner_.next_tick(now, out.devices)) return false;
  // The aligner numbers ticks from 0 again after a clock jump or reset: a new stream.
  if (out.devices.index == 0) {
    ++streams_;
    if (stream_) stream_->reset();
  }
  out.stream = streams_;
  features_.compute(out.devices, out.features);
  calibration_.add(out.devices);
  out.has_body = stream_.has_value();
  if (stream_)
    stream_->push(out.features, out.devices.poses[index(DeviceRole::head)].position,
                  out.devices.valid(), out.body);
  else
    out.body.valid = out.devices.valid();
  out.due_ns = now;
  out.compute_ns = monotonic_now() - t0;
  return true;
}

void BodyTracker::reset() noexcept {
  aligner_.reset();  // the next tick is number 0: poll restarts the body there
}

void BodyTracker::set_embedding_cadence(int ticks) noexcept {
  if (stream_) stream_->set_embedding_cadence(ticks);
}

Result<Calibration> BodyTracker::calibrate() {
  auto c = calibration_.result();
  if (c) set_skeleton(c.value().skeleton);
  return c;
}

void BodyTracker::set_skeleton(const Skeleton& s) noexcept {
  skeleton_ = s;
  if (stream_) stream_->set_skeleton(s);
}

}  // namespace sparsebody
