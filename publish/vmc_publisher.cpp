#include "publish/vmc_publisher.hpp"

#include "publish/humanoid_bones.hpp"
#include "publish/humanoid_rest.hpp"
#include "publish/udp_publisher.hpp"
#include "publish/unity_frame.hpp"

namespace sparsebody {

namespace {

class VmcPublisher final : public UdpPublisher {
 public:
  VmcPublisher(std::unique_ptr<UdpSender> sender, std::size_t max_bytes)
      : UdpPublisher(std::move(sender), max_bytes) {}
  std::string_view kind() const override { return "vmc"; }

  void publish(const TrackerTick& tick, const PublishContext& context) noexcept override {
    add(message("/VMC/Ext/OK", "iiii")
            .i(1)
            .i(context.calibrated ? 3 : 0)  // Calibrated : Uncalibrated
            .i(0)                           // calibration mode: normal
            .i(tick.body.valid ? 1 : 0));
    add(message("/VMC/Ext/T", "f").f(static_cast<float>(ns_to_seconds(tick.due_ns - context.started_ns))));
    add(pose("/VMC/Ext/Root/Pos", "root", Vec3::Zero(), Quat::Identity()));
    // The pelvis has no correction: Hips is its world pose.
    humanoid_rest_corrections(*context.skeleton, corrections_);
    const Pose& hips = tick.body.world[0];
    add(pose("/VMC/Ext/Bone/Pos", kHumanoidBoneNames[0], to_unity(hips.position),
             to_unity(hips.orientation)));
    for (std::size_t j = 1; j < kJointCount; ++j) {
      const Quat parent = corrections_[static_cast<std::size_t>(kJointParents[j])].conjugate();
      const Quat local = parent * tick.body.local_rotations[j] * corrections_[j];
      const Vec3 offset = parent * context.skeleton->offsets[j];
      add(pose("/VMC/Ext/Bone/Pos", kHumanoidBoneNames[j], to_unity(offset), to_unity(local)));
    }
    end_tick();
  }

 private:
  // Position, then the quaternion x, y, z, w (Unity's order).
  OscMessageWriter pose(std::string_view address, std::string_view name, const Vec3& p,
                        const Quat& q) noexcept {
    OscMessageWriter m = message(address, "sfffffff");
    m.s(name)
        .f(static_cast<float>(p.x()))
        .f(static_cast<float>(p.y()))
        .f(static_cast<float>(p.z()))
        .f(static_cast<float>(q.x()))
        .f(static_cast<float>(q.y()))
        .f(static_cast<float>(q.z()))
        .f(static_cast<float>(q.w()));
    return m;
  }

  RestCorrections corrections_;
};

}  // namespace

Result<std::unique_ptr<Publisher>> create_vmc_publisher(const VmcOptions& options) {
  auto sender = open_udp_target("vmc", options.host, options.port, options.max_datagram_bytes);
  if (!sender) return sender.error();
  return std::unique_ptr<Publisher>(
      new VmcPublisher(std::move(sender.value()), options.max_datagram_bytes));
}

}  // namespace sparsebody
