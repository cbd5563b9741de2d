// One browser's WebSocket to the web viewer: its own queue, written one message at a time
// on the server's thread. Bounded: at most options.max_queued_ticks ticks (the oldest not
// being written gives way to a new one, counted as dropped for this browser) and one status
// (a newer one replaces a waiting one); the page's calibrate requests are taken at most
// once a second, so their replies are few too.
#pragma once

#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "viewer/view_server_state.hpp"

namespace sparsebody {

class BrowserSocket;
using Browsers = std::vector<std::shared_ptr<BrowserSocket>>;

class BrowserSocket : public std::enable_shared_from_this<BrowserSocket> {
 public:
  enum class Kind { tick, status, reply };  // reply: the hello and calibration answers
  using Clock = std::chrono::steady_clock;

  // `all`: the server's list, which this joins once the handshake is done and leaves when
  // it closes (the server's thread only).
  BrowserSocket(boost::beast::tcp_stream stream, std::shared_ptr<ViewServerState> state, Browsers& all);
  ~BrowserSocket();
  BrowserSocket(const BrowserSocket&) = delete;
  BrowserSocket& operator=(const BrowserSocket&) = delete;

  // Answers the upgrade request, then sends the hello.
  void start(HttpRequest request);
  void deliver(std::shared_ptr<const std::string> text, Kind kind);
  // Closes a browser whose socket has taken nothing for options.stalled_after.
  void check_stalled(Clock::time_point now);
  void close();
  BrowserCounts counts(int browsers) const { return {browsers, sent_, dropped_}; }

 private:
  struct Item {
    std::shared_ptr<const std::string> text;
    Kind kind = Kind::tick;
  };

  void on_accept(boost::beast::error_code ec);
  void read();
  void on_read(boost::beast::error_code ec);
  void answer_calibrate();
  void write_next();
  void on_write(boost::beast::error_code ec);
  void finish();
  void erase(std::deque<Item>::iterator at);

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  std::shared_ptr<ViewServerState> state_;
  Browsers& all_;
  boost::beast::flat_buffer in_;
  std::deque<Item> queue_;
  std::size_t queued_ticks_ = 0;
  bool writing_ = false;
  bool done_ = false;
  Clock::time_point write_started_{};
  Clock::time_point last_calibrate_{};
  std::uint64_t sent_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace sparsebody
