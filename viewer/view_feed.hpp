// The hand-over from the pipeline thread to the web viewer's thread: a bounded queue of
// ticks (core/spsc_queue.hpp). push never blocks or allocates; a tick that finds the queue
// full is dropped and counted (the viewer's thread empties it every few milliseconds, so
// that happens only when that thread is stalled).
#pragma once

#include <atomic>
#include <cstdint>

#include "core/spsc_queue.hpp"
#include "viewer/view_tick.hpp"

namespace sparsebody {

class ViewFeed {
 public:
  // The producer: one pipeline thread at a time (a reload's next session starts only after
  // the old one's thread has ended).
  bool push(const ViewTick& tick) noexcept {
    if (!queue_.push(tick)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    pushed_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  // The viewer's thread.
  bool pop(ViewTick& out) noexcept { return queue_.pop(out); }

  std::uint64_t pushed() const noexcept { return pushed_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  SpscQueue<ViewTick, 64> queue_;
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace sparsebody
