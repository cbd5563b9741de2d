// Time is int64 nanoseconds from a monotonic clock everywhere in sparsebody.
#pragma once

#include <cmath>
#include <cstdint>

namespace sparsebody {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;

TimeNs monotonic_now();

inline double ns_to_seconds(TimeNs t) {
  return static_cast<double>(t) * 1e-9;
}
inline TimeNs seconds_to_ns(double s) {
  return static_cast<TimeNs>(std::llround(s * 1e9));
}
inline TimeNs period_ns(double rate_hz) {
  return seconds_to_ns(1.0 / rate_hz);
}

}  // namespace sparsebody
