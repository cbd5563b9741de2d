// Counts every heap allocation of the test binary that includes it (include it in exactly
// one file of a binary): malloc and its relatives are defined here, ahead of glibc's, and
// forward to glibc's own. operator new, std containers and Eigen's aligned_malloc all end
// in malloc, so nothing allocates unseen. glibc only (__libc_* entry points); the
// sanitizers' allocators forbid it, so sanitizer builds leave these binaries out.
#pragma once

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <malloc.h>
#include <pthread.h>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace sparsebody::testing {
inline std::atomic<long> g_allocations{0};
// 0: every thread's allocations count; else only this pthread's (for code that hands work
// to a thread of its own, such as the BVH recorder's writer).
inline std::atomic<pthread_t> g_only_thread{0};
inline long allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}
inline void count_allocation() {
  const pthread_t only = g_only_thread.load(std::memory_order_relaxed);
  if (only != 0 && only != pthread_self()) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
// Counts only the calling thread's allocations while it lives.
struct CountOnlyThisThread {
  CountOnlyThisThread() { g_only_thread.store(pthread_self()); }
  ~CountOnlyThisThread() { g_only_thread.store(0); }
};
}  // namespace sparsebody::testing

extern "C" {
void* malloc(std::size_t n) noexcept {
  sparsebody::testing::count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  sparsebody::testing::count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  sparsebody::testing::count_allocation();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  sparsebody::testing::count_allocation();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  return memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  void* p = memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept {
  __libc_free(p);
}
}
