#include "drivers/vrchat/vrchat_messages.hpp"

#include <array>
#include <cmath>

#include "core/unity_frame.hpp"

namespace sparsebody {

std::string_view to_string(VrchatRefusal r) noexcept {
  switch (r) {
    case VrchatRefusal::none:
      return "none";
    case VrchatRefusal::bad_arguments:
      return "arguments not 6 f";
    case VrchatRefusal::not_finite:
      return "NaN or infinity";
    case VrchatRefusal::too_far:
      return "position over 10 km";
    case VrchatRefusal::bad_angle:
      return "angle over 3600 degrees";
  }
  return "?";
}

VrchatDecodeResult decode_vrchat_message(const OscMessage& message, DeviceRole& role,
                                         Pose& pose) noexcept {
  const std::string_view address = message.address();
  DeviceRole found = DeviceRole::head;
  if (address == kVrchatHeadPose) {
    found = DeviceRole::head;
  } else if (address == kVrchatLeftWristPose) {
    found = DeviceRole::left_hand;
  } else if (address == kVrchatRightWristPose) {
    found = DeviceRole::right_hand;
  } else if (address.starts_with("/tracking/") || address.starts_with("/avatar/")) {
    return {VrchatDecode::ignored, VrchatRefusal::none};
  } else {
    return {VrchatDecode::unknown, VrchatRefusal::none};
  }
  if (message.size() < 6 || message.tags().substr(0, 6) != "ffffff")
    return {VrchatDecode::refused, VrchatRefusal::bad_arguments};
  std::array<double, 6> v{};
  std::size_t k = 0;
  for (const OscArg arg : message) {
    if (k == v.size()) break;  // surplus arguments: ignored
    v[k++] = static_cast<double>(*arg.float32());
  }
  for (const double x : v)
    if (!std::isfinite(x)) return {VrchatDecode::refused, VrchatRefusal::not_finite};
  const Vec3 p_unity(v[0], v[1], v[2]);
  if (p_unity.norm() > kVrchatMaxDistanceM) return {VrchatDecode::refused, VrchatRefusal::too_far};
  for (std::size_t a = 3; a < 6; ++a)
    if (std::abs(v[a]) > kVrchatMaxAngleDeg)
      return {VrchatDecode::refused, VrchatRefusal::bad_angle};
  const Quat q_unity = unity_quaternion_from_euler_degrees(Vec3(v[3], v[4], v[5]));
  role = found;
  pose = from_unity(Pose{p_unity, q_unity});
  return {VrchatDecode::pose, VrchatRefusal::none};
}

}  // namespace sparsebody
