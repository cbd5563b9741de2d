#include "publish/udp_sender.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cerrno>

namespace sparsebody {

namespace asio = boost::asio;
using asio::ip::udp;

struct UdpSender::Socket {
  asio::io_context io;
  udp::socket socket{io};
  udp::endpoint endpoint;
};

SendFailure classify_send_error(int e) noexcept {
  if (e == ECONNREFUSED) return SendFailure::refused;
  if (e == EHOSTUNREACH || e == ENETUNREACH || e == ENETDOWN || e == EHOSTDOWN)
    return SendFailure::unreachable;
  if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) return SendFailure::full;
  return SendFailure::other;
}

namespace {

bool no_route(const boost::system::error_code& ec) {
  return classify_send_error(ec.value()) == SendFailure::unreachable;
}

}  // namespace

UdpSender::UdpSender(std::unique_ptr<Socket> socket, std::string target)
    : socket_(std::move(socket)), target_(std::move(target)) {}

UdpSender::~UdpSender() = default;

Result<std::unique_ptr<UdpSender>> UdpSender::open(const std::string& host, std::uint16_t port) {
  auto s = std::make_unique<Socket>();
  boost::system::error_code ec;
  udp::resolver resolver(s->io);
  const auto found = resolver.resolve(host, std::to_string(port), ec);
  if (ec || found.empty())
    return Error{"cannot resolve UDP target " + host + ":" + std::to_string(port) + ": " +
                 (ec ? ec.message() : std::string("no address")) +
                 "; give an IP address or a host name this machine can resolve"};
  // IPv4 first: "localhost" may list ::1 first, and most receivers bind 0.0.0.0.
  udp::endpoint endpoint = found.begin()->endpoint();
  for (const auto& e : found)
    if (e.endpoint().address().is_v4()) {
      endpoint = e.endpoint();
      break;
    }
  s->endpoint = endpoint;
  if (s->socket.open(endpoint.protocol(), ec); ec)
    return Error{"cannot open a UDP socket: " + ec.message()};
  bool connected = true;
  if (s->socket.connect(endpoint, ec); ec) {
    if (!no_route(ec))
      return Error{"cannot address UDP target " + host + ":" + std::to_string(port) + ": " +
                   ec.message()};
    connected = false;  // the network is not up yet: send unconnected until it is
  }
  if (s->socket.non_blocking(true, ec); ec)
    return Error{"cannot make the UDP socket non-blocking: " + ec.message()};
  std::string target = endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  auto sender = std::unique_ptr<UdpSender>(new UdpSender(std::move(s), std::move(target)));
  sender->connected_.store(connected);
  return sender;
}

void UdpSender::send(std::span<const std::byte> datagram) noexcept {
  boost::system::error_code ec;
  const auto buffer = asio::buffer(datagram.data(), datagram.size());
  if (connected_.load(std::memory_order_relaxed)) {
    socket_->socket.send(buffer, 0, ec);
  } else {
    // Connecting a UDP socket only records the peer: a cheap, non-blocking system call.
    if (++sends_unconnected_ % 256 == 0) {
      boost::system::error_code connect_error;
      socket_->socket.connect(socket_->endpoint, connect_error);
      if (!connect_error) connected_.store(true, std::memory_order_relaxed);
    }
    socket_->socket.send_to(buffer, socket_->endpoint, 0, ec);
  }
  if (!ec) {
    datagrams_.fetch_add(1, std::memory_order_relaxed);
    bytes_.fetch_add(datagram.size(), std::memory_order_relaxed);
    return;
  }
  const int e = ec.value();
  last_error_.store(e, std::memory_order_relaxed);
  switch (classify_send_error(e)) {
    case SendFailure::refused: refused_.fetch_add(1, std::memory_order_relaxed); break;
    case SendFailure::unreachable: unreachable_.fetch_add(1, std::memory_order_relaxed); break;
    case SendFailure::full: full_.fetch_add(1, std::memory_order_relaxed); break;
    case SendFailure::other: other_.fetch_add(1, std::memory_order_relaxed); break;
  }
}

SendStats UdpSender::stats() const noexcept {
  SendStats s;
  s.datagrams = datagrams_.load(std::memory_order_relaxed);
  s.bytes = bytes_.load(std::memory_order_relaxed);
  s.refused = refused_.load(std::memory_order_relaxed);
  s.unreachable = unreachable_.load(std::memory_order_relaxed);
  s.full = full_.load(std::memory_order_relaxed);
  s.other = other_.load(std::memory_order_relaxed);
  s.last_error = last_error_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace sparsebody
