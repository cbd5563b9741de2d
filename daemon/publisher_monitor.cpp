#include "daemon/publisher_monitor.hpp"

#include <spdlog/spdlog.h>

#include <cstring>

namespace sparsebody {

namespace {

constexpr TimeNs kRepeatNs = 10 * kNsPerSecond;

std::string_view hint(int error) {
  switch (error) {
    case ECONNREFUSED: return "nothing listens on that port: start the receiver or fix the port";
    case EHOSTUNREACH:
    case ENETUNREACH: return "no route to that host: check the address and the network";
    case EAGAIN:
    case ENOBUFS: return "the socket buffer is full: the receiver or the network is too slow";
    default: return "check the target";
  }
}

}  // namespace

void PublisherMonitor::watch(const std::vector<std::unique_ptr<Publisher>>& publishers) {
  watched_.clear();
  for (const auto& p : publishers) watched_.push_back({p.get(), p->stats()});
}

void PublisherMonitor::check(TimeNs now) {
  for (Watched& w : watched_) {
    const PublisherStats s = w.publisher->stats();
    const std::uint64_t failed = s.send.failures() - w.logged.send.failures();
    const std::uint64_t dropped = s.dropped - w.logged.dropped;
    if (failed == 0 && dropped == 0) {
      if (w.failing && s.send.datagrams > w.logged.send.datagrams) {
        spdlog::info("{} {}: sending again", w.publisher->kind(), w.publisher->target());
        w.failing = false;
        w.logged = s;
      }
      continue;
    }
    if (w.failing && now - w.logged_ns < kRepeatNs) continue;
    if (failed > 0)
      spdlog::warn("{} {}: {} datagrams not delivered ({}); {}; the daemon keeps running",
                   w.publisher->kind(), w.publisher->target(), failed,
                   std::strerror(s.send.last_error), hint(s.send.last_error));
    if (dropped > 0)
      spdlog::warn("{} {}: {} ticks not published (queue full or too large for a datagram)",
                   w.publisher->kind(), w.publisher->target(), dropped);
    w.failing = true;
    w.logged = s;
    w.logged_ns = now;
  }
}

}  // namespace sparsebody
