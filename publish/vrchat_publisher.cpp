#include "publish/vrchat_publisher.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "publish/udp_publisher.hpp"
#include "core/unity_frame.hpp"

namespace sparsebody {

namespace {

// 8 trackers and the head are about 1 KB: one datagram.
constexpr std::size_t kDatagramBytes = 1500;

class VrchatPublisher final : public UdpPublisher {
 public:
  VrchatPublisher(std::unique_ptr<UdpSender> sender, const VrchatOptions& o)
      : UdpPublisher(std::move(sender), kDatagramBytes), options_(o) {
    for (std::size_t n = 0; n < options_.trackers.size(); ++n) {
      const std::string base = "/tracking/trackers/" + std::to_string(n + 1);
      position_addresses_[n] = base + "/position";
      rotation_addresses_[n] = base + "/rotation";
    }
  }

  std::string_view kind() const override { return "vrchat"; }

  void publish(const TrackerTick& tick, const PublishContext&) noexcept override {
    // A device lost: VRChat has no way to mark trackers as untracked, and a body guessed
    // from a device's last pose is worse than trackers that pause.
    if (!tick.body.valid) return;
    for (std::size_t n = 0; n < options_.trackers.size(); ++n) {
      const Pose& p = tick.body.world[index(options_.trackers[n])];
      add_vector(position_addresses_[n], to_unity(p.position));
      add_vector(rotation_addresses_[n], unity_euler_degrees(to_unity(p.orientation)));
    }
    const Pose& head = tick.body.world[index(Joint::head)];
    if (options_.head_position)
      add_vector("/tracking/trackers/head/position", to_unity(head.position));
    if (options_.head_rotation)
      add_vector("/tracking/trackers/head/rotation", Vec3(0.0, yaw_degrees(head), 0.0));
    end_tick();
  }

 private:
  void add_vector(std::string_view address, const Vec3& v) noexcept {
    add(message(address, "fff")
            .f(static_cast<float>(v.x()))
            .f(static_cast<float>(v.y()))
            .f(static_cast<float>(v.z())));
  }

  // Heading of the head's forward (+Z) axis about Unity's Y, in degrees.
  static double yaw_degrees(const Pose& head) {
    const Vec3 forward = to_unity(Vec3(head.orientation * Vec3::UnitZ()));
    return std::atan2(forward.x(), forward.z()) * 180.0 / std::numbers::pi;
  }

  VrchatOptions options_;
  std::array<std::string, kVrchatMaxTrackers> position_addresses_, rotation_addresses_;
};

}  // namespace

std::vector<Joint> default_vrchat_trackers() {
  return {Joint::pelvis,     Joint::left_ankle, Joint::right_ankle, Joint::left_knee,
          Joint::right_knee, Joint::spine3,     Joint::left_elbow,  Joint::right_elbow};
}

Result<std::unique_ptr<Publisher>> create_vrchat_publisher(const VrchatOptions& options) {
  VrchatOptions o = options;
  if (o.trackers.empty()) o.trackers = default_vrchat_trackers();
  if (o.trackers.size() > kVrchatMaxTrackers)
    return Error{"vrchat: " + std::to_string(o.trackers.size()) +
                 " trackers; VRChat takes at most 8"};
  auto sender = open_udp_target("vrchat", o.host, o.port, kDatagramBytes);
  if (!sender) return sender.error();
  return std::unique_ptr<Publisher>(new VrchatPublisher(std::move(sender.value()), o));
}

}  // namespace sparsebody
