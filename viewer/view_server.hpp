// The web viewer's server (docs/viewer.md): one page (viewer/web, served from disk) and a
// WebSocket stream at /stream of every tick the feed hands over, with the status twice a
// second, on a thread of its own (Boost.Beast, asynchronous).
//
// It never holds up the pipeline: ticks come through the feed's bounded queue, and each
// browser has its own bounded queue (viewer/browser_socket.hpp); a browser that reads too
// slowly loses its oldest ticks (counted, and shown to it), one that takes no data for
// stalled_after is closed. At most max_browsers watch at once; more get 503.
//
// Only this machine by default (127.0.0.1). Requests are checked by viewer/view_access.hpp
// (Host an IP address or localhost, a WebSocket's Origin the page's own), and the page may
// not be framed by another site.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "core/result.hpp"
#include "viewer/view_feed.hpp"
#include "viewer/view_messages.hpp"
#include "viewer/viewer_port.hpp"

namespace sparsebody {

struct ViewServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = kDefaultViewerPort;  // 0: any free one (port() says which)
  std::filesystem::path root;               // viewer/web_root.hpp find_web_root
  int max_browsers = 16;
  int max_connections = 32;  // HTTP and WebSocket together
  std::size_t max_queued_ticks = 64;
  std::chrono::milliseconds stalled_after{10'000};
  std::chrono::milliseconds status_every{500};
};

// What the server asks its owner, on the server's thread.
struct ViewServerHooks {
  std::function<ViewHello()> hello;  // for each browser that connects
  // The status and its text, while a browser watches.
  std::function<std::pair<nlohmann::json, std::string>()> status;
  // Starts a calibration: whether it started and what to tell the user. Unset: the page's
  // button is off.
  std::function<std::pair<bool, std::string>()> calibrate;
};

struct ViewServerStats {
  int browsers = 0;                 // watching now
  std::uint64_t browsers_seen = 0;  // since start
  std::uint64_t http_requests = 0;
  std::uint64_t refused = 0;        // malformed, too large, too slow, wrong Host or Origin, too many
  std::uint64_t ticks_in = 0;       // taken from the feed
  std::uint64_t ticks_sent = 0;     // to browsers, summed over them
  std::uint64_t ticks_dropped = 0;  // for slow browsers, summed over them
  std::uint64_t stalled = 0;        // browsers closed for taking no data
  std::int64_t queued = 0;          // messages waiting to be written, summed over browsers
};

class ViewServer {
 public:
  static Result<std::unique_ptr<ViewServer>> start(const ViewServerOptions& options,
                                                   std::shared_ptr<ViewFeed> feed,
                                                   ViewServerHooks hooks);
  virtual ~ViewServer() = default;
  virtual std::uint16_t port() const noexcept = 0;
  // "http://127.0.0.1:39545/" (the LAN address where it listens on 0.0.0.0 is the user's to
  // pick: this says 127.0.0.1).
  virtual std::string url() const = 0;
  virtual ViewServerStats stats() const noexcept = 0;
  // Closes every socket and ends the thread; the destructor does it too.
  virtual void stop() noexcept = 0;
};

}  // namespace sparsebody
