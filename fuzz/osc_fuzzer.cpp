// OSC input as the VMC and VRChat sources take it from any process on the host: the
// checked reader (core/osc_reader.hpp) on a datagram, then each message through both
// decoders. A pose they hand on must be finite and normalised.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "core/osc_reader.hpp"
#include "drivers/vmc_input/vmc_messages.hpp"
#include "drivers/vrchat/vrchat_messages.hpp"

namespace {

void check(const sparsebody::Pose& p) {
  if (!p.position.allFinite() || !p.orientation.coeffs().allFinite() ||
      std::abs(p.orientation.norm() - 1.0) > 1e-6)
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  const std::span<const std::byte> packet(reinterpret_cast<const std::byte*>(data), size);
  (void)read_osc_packet(packet, [](const OscMessage& m) {
    for (const OscArg a : m) (void)a;  // every argument readable
    VmcDevicePose vmc;
    if (decode_vmc_message(m, vmc).what == VmcDecode::pose) check(vmc.pose);
    DeviceRole role{};
    Pose pose;
    if (decode_vrchat_message(m, role, pose).what == VrchatDecode::pose) check(pose);
  });
  return 0;
}
