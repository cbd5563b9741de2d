#include "sparsebody/replay.hpp"

#include "api/convert.hpp"
#include "drivers/recorded_source.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody::api {

namespace {

std::unique_ptr<DeviceSource> recording(const std::vector<DeviceSample>& samples) {
  SourceInfo info;
  info.kind = "recording";
  info.name = "samples";
  return create_recorded_source(std::move(info), samples, Playback{});
}

}  // namespace

Result<Replay> replay(const Model& model, const std::vector<Sample>& samples,
                      const ReplayOptions& o) {
  return guarded(ErrorCode::invalid_argument, "replay", [&]() -> Result<Replay> {
    if (o.settings.timing != TrackerSettings::Timing::wait_for_samples)
      return Error{ErrorCode::invalid_argument,
                   "replay: settings.timing must be wait_for_samples (a replay waits for every "
                   "device by the offline rule)"};
    auto options = tracker_options(o.settings);
    if (!options) return options.error();

    Replay out;
    std::vector<DeviceSample> internal;
    internal.reserve(samples.size());
    for (const Sample& s : samples) {
      if (valid_device(s.device))
        internal.push_back(to_internal(s));
      else
        ++out.counts.rejected_device;
    }
    const auto& body_model = ModelAccess::body_model(model);
    if (o.calibrate) {
      auto source = recording(internal);
      auto c = calibrate_offline(*source, body_model->info().rate_hz);
      if (!c) return api_error(ErrorCode::calibration, c.error());
      options.value().skeleton = c.value().skeleton;
    }
    auto tracker = BodyTracker::create(body_model, options.value());
    if (!tracker) return api_error(ErrorCode::invalid_argument, tracker.error());
    auto source = recording(internal);
    Body body;
    const auto summary = replay_offline(tracker.value(), *source, [&](const TrackerTick& tick) {
      to_api(tick, body);
      out.bodies.push_back(body);
    });
    if (!summary) return api_error(ErrorCode::invalid_argument, summary.error());
    if (out.bodies.empty())
      return Error{ErrorCode::no_ticks, "replay: no tick is covered by all three devices"};
    out.skeleton = to_api(tracker.value().skeleton());
    const std::uint64_t rejected_device = out.counts.rejected_device;
    out.counts = to_api(summary.value().stats, rejected_device);
    return out;
  });
}

}  // namespace sparsebody::api
