// What the three network publishers share: a UdpSender, one tick's messages packed into
// bundles of at most max_datagram_bytes, and the counters. A subclass builds each message
// with message(), hands it to add(), and calls end_tick() once per tick.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <vector>

#include "publish/osc_writer.hpp"
#include "publish/publisher.hpp"

namespace sparsebody {

class UdpPublisher : public Publisher {
 public:
  const std::string& target() const override { return sender_->target(); }
  PublisherStats stats() const noexcept override;
  bool networked() const override { return true; }

 protected:
  UdpPublisher(std::unique_ptr<UdpSender> sender, std::size_t max_datagram_bytes);

  // A message in the publisher's one scratch buffer: add() it before building the next.
  OscMessageWriter message(std::string_view address, std::string_view tags) noexcept {
    return OscMessageWriter(message_, address, tags);
  }
  void add(const OscMessageWriter& m) noexcept;
  void end_tick() noexcept;

 private:
  void send(std::span<const std::byte> datagram) noexcept { sender_->send(datagram); }

  std::unique_ptr<UdpSender> sender_;
  std::vector<std::byte> bundle_;
  OscBundler bundler_;
  std::array<std::byte, 256> message_{};
  bool fitted_ = true;
  TickCounts counts_;
};

// The socket of a network publisher (`kind`: "vmc", "osc", ...): an Error, prefixed with
// the kind, unless 512 <= max_datagram_bytes <= 65507 (the largest UDP payload over IPv4)
// and the host resolves.
Result<std::unique_ptr<UdpSender>> open_udp_target(std::string_view kind, const std::string& host,
                                                   std::uint16_t port,
                                                   std::size_t max_datagram_bytes);

}  // namespace sparsebody
