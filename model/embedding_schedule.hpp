// When the motion embedding is computed. With cadence N > 1 the encoder pass is spread over
// N ticks so that no single tick pays for a whole pass: the job started at tick k (k = N,
// 2N, ...) runs a share of the encoder's stages on each of ticks k .. k+N-1 and its result
// is used from tick k+N-1 on. Tick 0 (stream start) computes its embedding at once. N = 1
// computes every tick's own embedding inline. training/sparsebody_train/inference.py
// (embedding_source_ticks) follows the same rule, and training uses it.
#pragma once

#include <cstdint>

namespace sparsebody {

// The tick whose causal window gives the embedding used at `tick`.
constexpr std::uint64_t embedding_source_tick(std::uint64_t tick, int cadence) {
  if (cadence <= 1) return tick;
  const auto n = static_cast<std::uint64_t>(cadence);
  return tick + 1 < n ? 0 : n * ((tick + 1 - n) / n);
}

// Stages [first, last) of an encoder pass of `stages` stages that slot `slot` (0 .. N-1)
// of an N-tick job runs: an even share, so that every stage runs exactly once.
struct StageRange {
  int first = 0, last = 0;
};
constexpr StageRange stages_for_slot(int slot, int cadence, int stages) {
  return {slot * stages / cadence, (slot + 1) * stages / cadence};
}

}  // namespace sparsebody
