// Between the API's plain types and the stages' own (Eigen) types: the one place the two
// meet. Private to the library.
#pragma once

#include <exception>
#include <string>

#include "core/device_sample.hpp"
#include "core/skeleton.hpp"
#include "model/body_model.hpp"
#include "pipeline/aligner.hpp"
#include "sparsebody/body.hpp"
#include "sparsebody/model.hpp"
#include "sparsebody/sample.hpp"
#include "sparsebody/tracker.hpp"
#include "tracker/body_tracker.hpp"

namespace sparsebody::api {

inline Vec3 to_api(const sparsebody::Vec3& v) noexcept {
  return {v.x(), v.y(), v.z()};
}
inline Quat to_api(const sparsebody::Quat& q) noexcept {
  return {q.w(), q.x(), q.y(), q.z()};
}
inline Pose to_api(const sparsebody::Pose& p) noexcept {
  return {to_api(p.position), to_api(p.orientation)};
}
inline sparsebody::Vec3 to_internal(const Vec3& v) noexcept {
  return {v.x, v.y, v.z};
}
inline sparsebody::Pose to_internal(const Pose& p) noexcept {
  sparsebody::Pose out;
  out.position = to_internal(p.position);
  out.orientation =
      sparsebody::Quat(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  return out;
}

inline bool valid_device(Device d) noexcept {
  return index(d) < kDeviceCount;
}
// Only for a sample whose device is valid_device.
inline DeviceSample to_internal(const Sample& s) noexcept {
  return {s.t_ns, static_cast<DeviceRole>(index(s.device)), to_internal(s.pose)};
}
inline Sample to_api(const DeviceSample& s) noexcept {
  return {s.t_ns, static_cast<Device>(sparsebody::index(s.device)), to_api(s.pose)};
}

sparsebody::Skeleton to_internal(const Skeleton& s) noexcept;
Skeleton to_api(const sparsebody::Skeleton& s) noexcept;

void to_api(const TrackerTick& tick, Body& out) noexcept;
PushResult to_api(sparsebody::PushResult r) noexcept;
TrackerCounts to_api(const InputStats& stats, std::uint64_t rejected_device) noexcept;

// An Error naming the setting that is out of range, else the tracker's options.
Result<TrackerOptions> tracker_options(const TrackerSettings& settings);
// libsparsebody's errors carry the stages' messages.
inline Error api_error(ErrorCode code, const sparsebody::Error& e) {
  return Error{code, e.message};
}

// Runs what an API call does and turns anything thrown below it (a filesystem error, memory
// running out) into its Error, so that no exception crosses the API.
template <class F>
auto guarded(ErrorCode code, const char* call, F&& f) noexcept -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    return Error{code, std::string(call) + ": " + e.what()};
  } catch (...) {
    return Error{code, std::string(call) + ": an unknown failure"};
  }
}

struct ModelAccess {
  static const std::shared_ptr<const BodyModel>& body_model(const Model& m) noexcept;
};

}  // namespace sparsebody::api
