// What every output does with a tick (after Monado's thin device table, as drivers/ does):
// the daemon sees a publisher only through this. Each publisher lives in one file pair and
// is made by its creation function; the network ones send through publish/udp_sender.
//
// publish() runs on the pipeline thread for every tick that carries a body: it must not
// block, allocate or throw. stats() is read from other threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/skeleton.hpp"
#include "publish/udp_sender.hpp"
#include "tracker/body_tracker.hpp"

namespace sparsebody {

// What a tick alone does not say.
struct PublishContext {
  const Skeleton* skeleton = nullptr;  // the one the body was computed on
  bool calibrated = false;             // a measured calibration is applied
  TimeNs started_ns = 0;               // when the daemon started (VMC's /VMC/Ext/T counts from it)
  // A recording played as fast as possible: nobody waits on the ticks, so a publisher that
  // queues (the BVH recorder) waits for room instead of dropping.
  bool offline = false;
  // Set when the session is stopping: a publisher waiting for room gives up.
  const std::atomic<bool>* stopping = nullptr;
  // The earliest the tick can have become ready (daemon/session.cpp ready_after), so that a
  // publisher can tell its latency; 0 offline.
  TimeNs ready_after_ns = 0;
};

struct PublisherStats {
  std::uint64_t ticks = 0;    // ticks published
  std::uint64_t dropped = 0;  // ticks not published (a full queue, an encoding that did not fit)
  SendStats send;             // network publishers only
};

// A publisher's tick counts: counted on the pipeline thread, read by stats() on others.
class TickCounts {
 public:
  void published() noexcept { ticks_.fetch_add(1, std::memory_order_relaxed); }
  void dropped() noexcept { dropped_.fetch_add(1, std::memory_order_relaxed); }
  void count(bool was_published) noexcept { was_published ? published() : dropped(); }
  PublisherStats stats() const noexcept {
    PublisherStats s;
    s.ticks = ticks_.load(std::memory_order_relaxed);
    s.dropped = dropped_.load(std::memory_order_relaxed);
    return s;
  }

 private:
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual std::string_view kind() const = 0;  // "vmc", "vrchat", "osc", "bvh", "view"
  virtual const std::string& target() const = 0;  // "127.0.0.1:39539" or a file
  virtual void publish(const TrackerTick& tick, const PublishContext& context) noexcept = 0;
  virtual PublisherStats stats() const noexcept = 0;
  // Sends datagrams (stats().send is meaningful), as opposed to writing a file.
  virtual bool networked() const { return false; }
  // Finishes what was published (a recorder completes its file); off the pipeline thread.
  virtual Status close() { return Ok{}; }
};

}  // namespace sparsebody
