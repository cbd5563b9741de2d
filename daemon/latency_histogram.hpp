// Fixed-size latency histogram (10 us bins to 50 ms, one overflow bin): the pipeline
// thread adds to it every tick without allocating; percentiles are read from a copy.
#pragma once

#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace sparsebody {

class LatencyHistogram {
 public:
  static constexpr TimeNs kBinNs = 10'000;
  static constexpr std::size_t kBins = 5000;

  void add(TimeNs ns) noexcept {
    const std::size_t b = ns <= 0 ? 0 : static_cast<std::size_t>(ns / kBinNs);
    ++bins_[b < kBins ? b : kBins];
    ++count_;
  }
  std::uint64_t count() const { return count_; }
  // Upper edge of the bin holding the q-quantile, in milliseconds (0 when empty); past the
  // last bin, the histogram's range.
  double percentile_ms(double q) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b <= kBins; ++b) {
      seen += bins_[b];
      if (seen >= rank) return static_cast<double>((b + 1) * kBinNs) / 1e6;
    }
    return static_cast<double>((kBins + 1) * kBinNs) / 1e6;
  }

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
};

}  // namespace sparsebody
