#include "viewer/view_publisher.hpp"

namespace sparsebody {

namespace {

class ViewPublisher final : public Publisher {
 public:
  ViewPublisher(std::shared_ptr<ViewFeed> feed, std::string target)
      : feed_(std::move(feed)), target_(std::move(target)) {}

  std::string_view kind() const override { return "view"; }
  const std::string& target() const override { return target_; }

  void publish(const TrackerTick& tick, const PublishContext& context) noexcept override {
    // Last of the publishers (daemon/session.cpp), so that this is the tick's latency to
    // the last datagram sent, as the status's sample_to_send measures it.
    const TimeNs latency = context.ready_after_ns > 0 ? monotonic_now() - context.ready_after_ns : 0;
    fill_view_tick(tick, latency, tick_);
    counts_.count(feed_->push(tick_));
  }

  PublisherStats stats() const noexcept override { return counts_.stats(); }

 private:
  std::shared_ptr<ViewFeed> feed_;
  std::string target_;
  ViewTick tick_;  // filled in place: no copy of the body on the stack per tick
  TickCounts counts_;
};

}  // namespace

std::unique_ptr<Publisher> create_view_publisher(std::shared_ptr<ViewFeed> feed, std::string target) {
  return std::make_unique<ViewPublisher>(std::move(feed), std::move(target));
}

}  // namespace sparsebody
