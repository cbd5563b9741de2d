#include "sparsebody/tracker.hpp"

#include <optional>

#include "api/convert.hpp"

namespace sparsebody::api {

struct Tracker::Impl {
  explicit Impl(BodyTracker t) : tracker(std::move(t)), skeleton(to_api(tracker.skeleton())) {}
  BodyTracker tracker;
  Skeleton skeleton;
  TrackerTick tick;  // poll's scratch: a tick is large, and poll must not allocate
  std::uint64_t rejected_device = 0;
};

Result<Tracker> Tracker::create(const Model& model, const TrackerSettings& settings) {
  return guarded(ErrorCode::invalid_argument, "Tracker::create", [&]() -> Result<Tracker> {
    auto options = tracker_options(settings);
    if (!options) return options.error();
    auto tracker = BodyTracker::create(ModelAccess::body_model(model), options.value());
    if (!tracker) return api_error(ErrorCode::invalid_argument, tracker.error());
    return Tracker(std::make_unique<Impl>(std::move(tracker.value())));
  });
}

Tracker::Tracker(std::unique_ptr<Impl> impl) noexcept : impl_(std::move(impl)) {}
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;
Tracker::~Tracker() = default;

PushResult Tracker::push(const Sample& sample) noexcept {
  if (!valid_device(sample.device)) {
    ++impl_->rejected_device;
    return PushResult::rejected_device;
  }
  return to_api(impl_->tracker.push(to_internal(sample)));
}

bool Tracker::poll(std::int64_t now_ns, Body& out) noexcept {
  if (!impl_->tracker.poll(now_ns, impl_->tick)) return false;
  to_api(impl_->tick, out);
  return true;
}

void Tracker::reset() noexcept {
  impl_->tracker.reset();
  impl_->tracker.restart_calibration();
}

TrackerCounts Tracker::counts() const noexcept {
  return to_api(impl_->tracker.stats(), impl_->rejected_device);
}

double Tracker::rate_hz() const noexcept {
  return impl_->tracker.rate_hz();
}

const Skeleton& Tracker::skeleton() const noexcept {
  return impl_->skeleton;
}

Result<Skeleton> Tracker::calibrate() {
  return guarded(ErrorCode::calibration, "Tracker::calibrate", [&]() -> Result<Skeleton> {
    auto c = impl_->tracker.calibrate();
    if (!c) return api_error(ErrorCode::calibration, c.error());
    impl_->skeleton = to_api(impl_->tracker.skeleton());
    return impl_->skeleton;
  });
}

}  // namespace sparsebody::api
