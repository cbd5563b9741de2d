// A live source that listens on a UDP port (VMC input, VRChat's tracking output): what they
// share apart from what a datagram means. The address is resolved and the socket bound at
// creation, with errors that say what to do; the port can be shared across a reload; the
// first link takes that socket and a later one (after a broken socket) binds the same
// address again; each pump drains the datagrams into the driver's reader without
// allocating (the buffer holds any datagram, 65,536 bytes).
#pragma once

#include <boost/asio/ip/udp.hpp>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/fixed_text.hpp"
#include "core/result.hpp"
#include "core/time.hpp"
#include "drivers/live/live_source.hpp"

namespace sparsebody {

// What the errors call the port and how to fix one in use ("VMC input"; "another program
// already listens there (...)"). Both must outlive the source: string literals.
struct UdpListenerWords {
  std::string_view what;
  std::string_view in_use;
};

// The driver's part, on the source's reader thread.
class DatagramReader {
 public:
  virtual ~DatagramReader() = default;
  virtual void on_datagram(SampleSink& sink, std::span<const std::byte> datagram,
                           const boost::asio::ip::udp::endpoint& from, TimeNs t) noexcept = 0;
  // After every pump: redo health().detail if something changed; `now`: at once, whatever
  // changed (a new link).
  virtual void describe(SampleSink& sink, bool now) noexcept = 0;
};

struct UdpListener {
  boost::asio::ip::udp::endpoint local;  // as bound (the kernel's port when 0 was asked for)
  std::string local_text;                // "127.0.0.1:39540"
  DeviceOpener open;                     // for create_live_source
};

// Binds host:port (SO_REUSEPORT: a reload builds the next session, this port's socket
// included, before it stops the running one; Linux lets only one user's sockets share it).
Result<UdpListener> open_udp_listener(const std::string& host, std::uint16_t port,
                                      const UdpListenerWords& words,
                                      std::shared_ptr<DatagramReader> reader);

// "127.0.0.1:39540" or "[::1]:39540", without allocating.
void append_endpoint(FixedText<>& out, const boost::asio::ip::udp::endpoint& e) noexcept;
std::string endpoint_text(const boost::asio::ip::udp::endpoint& e);

}  // namespace sparsebody
