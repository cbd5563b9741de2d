#include "publish/udp_publisher.hpp"

#include <string>

namespace sparsebody {

UdpPublisher::UdpPublisher(std::unique_ptr<UdpSender> sender, std::size_t max_datagram_bytes)
    : sender_(std::move(sender)), bundle_(max_datagram_bytes), bundler_(bundle_) {}

void UdpPublisher::add(const OscMessageWriter& m) noexcept {
  const bool added = m.ok() && bundler_.add(m.bytes(), [this](auto d) { send(d); });
  fitted_ = fitted_ && added;
}

void UdpPublisher::end_tick() noexcept {
  bundler_.flush([this](auto d) { send(d); });
  counts_.published();
  if (!fitted_) counts_.dropped();
  fitted_ = true;
}

PublisherStats UdpPublisher::stats() const noexcept {
  PublisherStats s = counts_.stats();
  s.send = sender_->stats();
  return s;
}

Result<std::unique_ptr<UdpSender>> open_udp_target(std::string_view kind, const std::string& host,
                                                   std::uint16_t port,
                                                   std::size_t max_datagram_bytes) {
  if (max_datagram_bytes < 512 || max_datagram_bytes > 65507)
    return Error{std::string(kind) + ": max_datagram_bytes " + std::to_string(max_datagram_bytes) +
                 " is out of range; give 512 to 65507"};
  auto sender = UdpSender::open(host, port);
  if (!sender) return Error{std::string(kind) + ": " + sender.error().message};
  return sender;
}

}  // namespace sparsebody
