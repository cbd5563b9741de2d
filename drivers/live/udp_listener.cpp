#include "drivers/live/udp_listener.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>

#include <array>
#include <boost/asio/io_context.hpp>
#include <cerrno>
#include <optional>

namespace sparsebody {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {

constexpr std::size_t kReceiveBytes = 65536;  // any UDP datagram
constexpr int kMaxDatagramsPerPump = 256;     // then back to the reader loop (stop, health)

std::string hint_for(const boost::system::error_code& ec, const UdpListenerWords& words) {
  switch (ec.value()) {
    case EADDRINUSE:
      return std::string(words.in_use);
    case EADDRNOTAVAIL:
      return "this machine has no such address: use 127.0.0.1 (this machine only), 0.0.0.0 (every "
             "interface) or one of its own addresses";
    case EACCES:
      return "ports below 1024 need privileges: use one above 1023";
    default:
      return "check the host and port";
  }
}

Result<udp::endpoint> resolve_address(asio::io_context& io, const std::string& host,
                                      std::uint16_t port, const UdpListenerWords& words) {
  boost::system::error_code ec;
  udp::resolver resolver(io);
  const auto found = resolver.resolve(host, std::to_string(port),
                                      udp::resolver::passive | udp::resolver::numeric_service, ec);
  if (ec || found.empty())
    return Error{"cannot listen for " + std::string(words.what) + " on " + host + ":" +
                 std::to_string(port) + ": " + (ec ? ec.message() : std::string("no address")) +
                 "; give an IP address of this machine (127.0.0.1, 0.0.0.0) or a name it resolves"};
  for (const auto& e : found)
    if (e.endpoint().address().is_v4()) return e.endpoint();
  return found.begin()->endpoint();
}

Result<udp::socket> bind_socket(asio::io_context& io, const udp::endpoint& where,
                                const std::string& named, const UdpListenerWords& words) {
  boost::system::error_code ec;
  udp::socket s(io);
  const auto fail = [&](std::string_view what) -> Error {
    return Error{"cannot " + std::string(what) + " for " + std::string(words.what) + " on " +
                 named + ": " + ec.message() + "; " + hint_for(ec, words)};
  };
  if (s.open(where.protocol(), ec); ec) return fail("open a UDP socket");
  using reuse_port = asio::detail::socket_option::boolean<SOL_SOCKET, SO_REUSEPORT>;
  if (s.set_option(reuse_port(true), ec); ec) return fail("share the port across a reload");
  if (s.bind(where, ec); ec) return fail("listen");
  if (s.non_blocking(true, ec); ec) return fail("make the socket non-blocking");
  return s;
}

// What outlives one link: the socket bound at creation (until the first link takes it).
struct Port {
  asio::io_context io;
  std::optional<udp::socket> bound;
  udp::endpoint local;
  std::string local_text;
  UdpListenerWords words;
  std::shared_ptr<DatagramReader> reader;
  std::array<std::byte, kReceiveBytes> buffer{};
};

class UdpLink final : public DeviceLink {
 public:
  UdpLink(std::shared_ptr<Port> port, udp::socket socket)
      : port_(std::move(port)), socket_(std::move(socket)) {}

  bool pump(SampleSink& sink, int timeout_ms) override {
    pollfd p{socket_.native_handle(), POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready < 0 && errno != EINTR) return false;
    for (int n = 0; ready > 0 && n < kMaxDatagramsPerPump; ++n) {
      udp::endpoint from;
      boost::system::error_code ec;
      const std::size_t size = socket_.receive_from(asio::buffer(port_->buffer), from, 0, ec);
      if (ec == asio::error::would_block || ec == asio::error::try_again) break;
      if (ec == asio::error::connection_refused || ec == asio::error::interrupted) continue;
      if (ec) return false;  // the socket is broken: the live layer binds it again
      port_->reader->on_datagram(sink, std::span<const std::byte>(port_->buffer.data(), size), from,
                                 monotonic_now());
    }
    port_->reader->describe(sink, false);
    return true;
  }

 private:
  std::shared_ptr<Port> port_;
  udp::socket socket_;
};

}  // namespace

Result<UdpListener> open_udp_listener(const std::string& host, std::uint16_t port,
                                      const UdpListenerWords& words,
                                      std::shared_ptr<DatagramReader> reader) {
  auto p = std::make_shared<Port>();
  p->words = words;
  p->reader = std::move(reader);
  Result<udp::endpoint> where = resolve_address(p->io, host, port, words);
  if (!where) return where.error();
  const std::string named = host + ":" + std::to_string(port);
  Result<udp::socket> socket = bind_socket(p->io, where.value(), named, words);
  if (!socket) return socket.error();
  boost::system::error_code ec;
  p->local = socket.value().local_endpoint(ec);
  if (ec)
    return Error{"cannot read the address of the socket for " + std::string(words.what) + " (" +
                 named + "): " + ec.message()};
  p->local_text = endpoint_text(p->local);
  p->bound.emplace(std::move(socket).value());

  UdpListener out;
  out.local = p->local;
  out.local_text = p->local_text;
  out.open = [p](SampleSink& sink) -> Result<std::unique_ptr<DeviceLink>> {
    std::optional<udp::socket> taken = std::move(p->bound);
    p->bound.reset();
    if (!taken) {  // a link was lost: bind the same address and port again
      Result<udp::socket> again = bind_socket(p->io, p->local, p->local_text, p->words);
      if (!again) return again.error();
      taken.emplace(std::move(again).value());
    }
    auto link = std::make_unique<UdpLink>(p, std::move(*taken));
    p->reader->describe(sink, true);
    return std::unique_ptr<DeviceLink>(std::move(link));
  };
  return out;
}

void append_endpoint(FixedText<>& out, const udp::endpoint& e) noexcept {
  std::array<char, INET6_ADDRSTRLEN> address{};
  const sockaddr* sa = e.data();
  const void* raw =
      sa->sa_family == AF_INET6
          ? static_cast<const void*>(&reinterpret_cast<const sockaddr_in6*>(sa)->sin6_addr)
          : static_cast<const void*>(&reinterpret_cast<const sockaddr_in*>(sa)->sin_addr);
  if (::inet_ntop(sa->sa_family, raw, address.data(), address.size()) == nullptr) address[0] = '\0';
  const bool v6 = sa->sa_family == AF_INET6;
  out << (v6 ? "[" : "") << std::string_view(address.data()) << (v6 ? "]:" : ":")
      << std::uint64_t{e.port()};
}

std::string endpoint_text(const udp::endpoint& e) {
  FixedText<> t;
  append_endpoint(t, e);
  return std::string(t.view());
}

}  // namespace sparsebody
