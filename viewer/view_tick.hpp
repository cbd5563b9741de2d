// What the web viewer draws of one tick: the body's joints in the world, the three devices'
// poses and states, and (offline, from a BVH) the source motion's joints beside them. Plain
// data of fixed size, so that the pipeline thread fills one and hands it over without
// allocating (viewer/view_feed.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "core/conventions.hpp"
#include "core/device_sample.hpp"
#include "core/forward_kinematics.hpp"
#include "pipeline/aligned_frame.hpp"

namespace sparsebody {

struct TrackerTick;

struct ViewDevice {
  std::array<float, 3> position{};
  std::array<float, 4> orientation{1, 0, 0, 0};  // w, x, y, z
  DeviceState state = DeviceState::lost;
};

struct ViewTick {
  std::uint64_t index = 0;  // the tick's number in its stream
  double t_s = 0;           // the tick instant, seconds
  bool valid = false;       // every device was tracked
  std::array<std::array<float, 3>, kJointCount> joints{};
  bool has_truth = false;
  std::array<std::array<float, 3>, kJointCount> truth{};
  std::array<ViewDevice, kDeviceCount> devices{};
  // The tick's newest sample in to the viewer's hand-over (real time only), and the
  // tracker's own time on it; NaN where unknown.
  float latency_ms = std::numeric_limits<float>::quiet_NaN();
  float compute_ms = std::numeric_limits<float>::quiet_NaN();
};

// The tick's body and devices; latency_ns 0 leaves latency_ms unknown.
void fill_view_tick(const TrackerTick& tick, TimeNs latency_ns, ViewTick& out) noexcept;
void set_view_truth(const JointPoses& truth, ViewTick& out) noexcept;

}  // namespace sparsebody
