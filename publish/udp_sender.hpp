// A UDP destination (Boost.Asio) that never blocks the pipeline: the socket is connected
// (so that the kernel reports a closed port as ECONNREFUSED on a later send instead of
// dropping it silently) and non-blocking (a full socket buffer drops the datagram). A
// target with no route yet (the network is not up) is not an error: the socket stays
// unconnected, sends go out with sendto, and connecting is tried again every 256 sends.
// Every failure is counted, never thrown and never logged here: the daemon's control
// thread reads the counters and logs them, rate-limited (daemon/publisher_monitor).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/result.hpp"

namespace sparsebody {

struct SendStats {
  std::uint64_t datagrams = 0;  // handed to the kernel
  std::uint64_t bytes = 0;
  std::uint64_t refused = 0;      // nobody listening on the port (ICMP port unreachable)
  std::uint64_t unreachable = 0;  // no route to the host or network
  std::uint64_t full = 0;         // socket buffer full: dropped instead of waiting
  std::uint64_t other = 0;        // any other send error
  int last_error = 0;             // errno of the newest failure, 0 if none
  std::uint64_t failures() const { return refused + unreachable + full + other; }
};

enum class SendFailure { refused, unreachable, full, other };
// How a send's errno is counted.
SendFailure classify_send_error(int error) noexcept;

class UdpSender {
 public:
  // Resolves `host` once (a name lookup may block, so this happens at start-up only).
  static Result<std::unique_ptr<UdpSender>> open(const std::string& host, std::uint16_t port);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;

  // Real-time safe: one non-blocking send, no allocation.
  void send(std::span<const std::byte> datagram) noexcept;
  SendStats stats() const noexcept;
  // "host:port" as resolved, for logs and the status interface.
  const std::string& target() const { return target_; }
  bool connected() const noexcept { return connected_.load(std::memory_order_relaxed); }

 private:
  struct Socket;
  UdpSender(std::unique_ptr<Socket> socket, std::string target);

  std::unique_ptr<Socket> socket_;
  std::string target_;
  std::atomic<std::uint64_t> datagrams_{0}, bytes_{0}, refused_{0}, unreachable_{0}, full_{0},
      other_{0};
  std::atomic<int> last_error_{0};
  std::atomic<bool> connected_{false};
  std::uint32_t sends_unconnected_ = 0;
};

}  // namespace sparsebody
