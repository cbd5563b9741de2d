#include "core/tcp_listener.hpp"

#include <pthread.h>

#include <chrono>
#include <exception>

namespace sparsebody {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

Status TcpListener::listen(const TcpListenOptions& o) {
  const std::string named = o.host + ":" + std::to_string(o.port);
  boost::system::error_code ec;
  tcp::resolver resolver(acceptor_.get_executor());
  const auto found = resolver.resolve(o.host, std::to_string(o.port),
                                      tcp::resolver::passive | tcp::resolver::numeric_service, ec);
  if (ec || found.empty())
    return Error{"cannot listen for " + o.what + " on " + named + ": " +
                 (ec ? ec.message() : std::string("no address")) +
                 "; give an IP address of this machine (127.0.0.1, 0.0.0.0)"};
  tcp::endpoint where = found.begin()->endpoint();
  for (const auto& e : found)
    if (e.endpoint().address().is_v4()) {
      where = e.endpoint();
      break;
    }
  const auto fail = [&](std::string_view step) -> Error {
    return Error{"cannot " + std::string(step) + " for " + o.what + " on " + named + ": " +
                 ec.message() +
                 (ec.value() == EADDRINUSE ? "; another program listens there: choose another " +
                                                 o.port_key + ", or 0 for any free one"
                                           : std::string())};
  };
  if (acceptor_.open(where.protocol(), ec); ec) return fail("open a TCP socket");
  if (acceptor_.set_option(tcp::acceptor::reuse_address(true), ec); ec) return fail("set SO_REUSEADDR");
  if (o.share_port) {
    using reuse_port = asio::detail::socket_option::boolean<SOL_SOCKET, SO_REUSEPORT>;
    if (acceptor_.set_option(reuse_port(true), ec); ec) return fail("set SO_REUSEPORT");
  }
  if (acceptor_.bind(where, ec); ec) return fail("listen");
  if (acceptor_.listen(asio::socket_base::max_listen_connections, ec); ec) return fail("listen");
  port_ = acceptor_.local_endpoint(ec).port();
  return Ok{};
}

void TcpListener::accept(OnSocket on_socket, std::atomic<std::uint64_t>* errors) {
  if (on_socket) on_socket_ = std::move(on_socket);
  if (errors) errors_ = errors;
  acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
    if (ec) {
      if (errors_) ++*errors_;
      retry_.expires_after(std::chrono::milliseconds(100));
      retry_.async_wait([this](boost::system::error_code e) {
        if (!e) accept({}, nullptr);
      });
      return;
    }
    // Re-armed first: a handler that throws (counted by run_io_thread) stops no accepting.
    accept({}, nullptr);
    on_socket_(std::move(socket));
  });
}

void TcpListener::close() noexcept {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  retry_.cancel();
}

std::thread run_io_thread(asio::io_context& io, const char* name, std::atomic<std::uint64_t>& errors) {
  return std::thread([&io, name, &errors] {
    pthread_setname_np(pthread_self(), name);
    for (;;) {
      try {
        io.run();
        return;
      } catch (const std::exception&) {
        ++errors;
      }
    }
  });
}

}  // namespace sparsebody
