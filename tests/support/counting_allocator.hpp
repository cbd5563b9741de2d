// Replaces the global operator new of the test binary that includes it (include it in
// exactly one file of a binary) so tests can prove a code path allocates nothing.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace sparsebody::testing {
inline std::atomic<long> g_allocations{0};
inline long allocations() {
  return g_allocations.load();
}
}  // namespace sparsebody::testing

// GCC cannot see that operator new below is malloc, and flags the matching free.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++sparsebody::testing::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
