#include "publish/osc_publisher.hpp"

#include "publish/udp_publisher.hpp"

namespace sparsebody {

namespace {

class OscPublisher final : public UdpPublisher {
 public:
  OscPublisher(std::unique_ptr<UdpSender> sender, std::size_t max_bytes)
      : UdpPublisher(std::move(sender), max_bytes) {
    for (std::size_t j = 0; j < kJointCount; ++j)
      addresses_[j] = "/sparsebody/joint/" + std::string(kJointNames[j]);
  }

  std::string_view kind() const override { return "osc"; }

  void publish(const TrackerTick& tick, const PublishContext& context) noexcept override {
    const auto& state = tick.devices.state;
    add(message("/sparsebody/frame", "hhiiiiii")
            .h(tick.devices.t_ns)
            .h(static_cast<std::int64_t>(tick.devices.index))
            .i(tick.body.valid ? 1 : 0)
            .i(static_cast<std::int32_t>(tick.stream))
            .i(context.calibrated ? 1 : 0)
            .i(static_cast<std::int32_t>(state[0]))
            .i(static_cast<std::int32_t>(state[1]))
            .i(static_cast<std::int32_t>(state[2])));
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const Pose& p = tick.body.world[j];
      add(message(addresses_[j], "fffffff")
              .f(static_cast<float>(p.position.x()))
              .f(static_cast<float>(p.position.y()))
              .f(static_cast<float>(p.position.z()))
              .f(static_cast<float>(p.orientation.w()))
              .f(static_cast<float>(p.orientation.x()))
              .f(static_cast<float>(p.orientation.y()))
              .f(static_cast<float>(p.orientation.z())));
    }
    end_tick();
  }

 private:
  std::array<std::string, kJointCount> addresses_;
};

}  // namespace

Result<std::unique_ptr<Publisher>> create_osc_publisher(const OscOptions& options) {
  auto sender = open_udp_target("osc", options.host, options.port, options.max_datagram_bytes);
  if (!sender) return sender.error();
  return std::unique_ptr<Publisher>(
      new OscPublisher(std::move(sender.value()), options.max_datagram_bytes));
}

}  // namespace sparsebody
