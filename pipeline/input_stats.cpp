#include "pipeline/input_stats.hpp"

#include <fmt/format.h>

namespace sparsebody {

std::string InputStats::summary() const {
  std::string out = fmt::format("{} ticks, {} clock jumps", ticks, clock_jumps);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const DeviceInputStats& s = device[d];
    out += fmt::format(
        "; {}: {} accepted, {} renormalised, rejected {} (non-finite {}, quaternion {}, "
        "out-of-order {}, duplicate {}), {} overflowed, lost {}x, recovered {}x, "
        "{} ticks extrapolated",
        kDeviceNames[d], s.accepted, s.renormalised, s.rejected(), s.rejected_non_finite,
        s.rejected_quaternion, s.rejected_out_of_order, s.rejected_duplicate, s.overflow_dropped,
        s.lost_events, s.recovered_events, s.extrapolated_ticks);
  }
  return out;
}

}  // namespace sparsebody
