// What the web viewer's server and its connections share (viewer/view_server.cpp,
// viewer/browser_socket.cpp): the options and hooks, and the counters stats() reads from
// other threads. Everything else is touched on the server's thread only.
#pragma once

#include <atomic>
#include <cstdint>

#include "core/http_connection.hpp"
#include "viewer/view_server.hpp"

namespace sparsebody {

struct ViewServerState {
  ViewServerOptions options;
  ViewServerHooks hooks;
  HttpCounters http;
  std::atomic<int> browsers{0};
  std::atomic<std::uint64_t> browsers_seen{0}, ticks_in{0}, ticks_sent{0}, ticks_dropped{0}, stalled{0};
  std::atomic<std::int64_t> queued{0};  // messages waiting in every browser's queue
};

}  // namespace sparsebody
