// How the aligner turns device samples into ticks, and what it accepts.
#pragma once

#include "core/conventions.hpp"
#include "core/time.hpp"

namespace sparsebody {

// What a live tick does when a device has no sample at or after the tick yet.
enum class LatePolicy {
  wait,         // hold the tick until the device reports (or is declared lost)
  extrapolate,  // emit on time, extrapolating the device up to max_extrapolation_ns
};

struct AlignerConfig {
  double rate_hz = kModelRateHz;  // the model's tick rate
  LatePolicy policy = LatePolicy::wait;
  TimeNs max_extrapolation_ns = 20'000'000;  // extrapolate: furthest beyond the newest sample
  TimeNs lost_after_ns = 250'000'000;        // a device silent this long is lost
  TimeNs clock_jump_ns = 1'000'000'000;      // a timestamp this far off resets everything
  double quat_norm_tolerance = 0.01;         // | |q| - 1 | up to this is renormalised
};

}  // namespace sparsebody
