// A listening TCP socket on an io_context (Boost.Asio) and its accept loop: what every
// server of the daemon shares (the OSCQuery service, the web viewer). It resolves the host
// (IPv4 preferred, as the OSC ports do: drivers/live/udp_listener), says in one line what
// failed and what to do, backs off after an accept error (out of file descriptors) instead
// of spinning, and hands each accepted socket to the server.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "core/result.hpp"

namespace sparsebody {

struct TcpListenOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;  // 0: any free port
  // SO_REUSEPORT: a reload starts the next session before it stops this one, so the next
  // one's server binds while this one still listens (the OSCQuery service). A server that
  // lives across reloads leaves it off, so that a second daemon on the port is refused.
  bool share_port = false;
  std::string what = "a server";  // for messages: "cannot listen for OSCQuery on ..."
  std::string port_key = "port";   // the config key a user changes when the port is taken
};

class TcpListener {
 public:
  using OnSocket = std::function<void(boost::asio::ip::tcp::socket)>;

  explicit TcpListener(boost::asio::io_context& io) : acceptor_(io), retry_(io) {}

  // Binds and listens; an Error naming the address when it cannot.
  Status listen(const TcpListenOptions& options);
  // Accepts until close(), on the io_context's thread; each accept error counts in
  // `errors` and waits 100 ms before the next try.
  void accept(OnSocket on_socket, std::atomic<std::uint64_t>* errors);
  void close() noexcept;
  std::uint16_t port() const noexcept { return port_; }

 private:
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer retry_;
  OnSocket on_socket_;
  std::atomic<std::uint64_t>* errors_ = nullptr;
  std::uint16_t port_ = 0;
};

// Runs `io` on a new thread named `name` until it is stopped. A handler that throws
// (memory running out) costs its request, counted in `errors`, not the process.
std::thread run_io_thread(boost::asio::io_context& io, const char* name,
                          std::atomic<std::uint64_t>& errors);

}  // namespace sparsebody
