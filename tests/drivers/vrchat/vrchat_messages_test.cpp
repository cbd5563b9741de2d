// VRChat's head and wrist messages, decoded against hand-computed cases: Unity's Euler
// order (Quaternion.Euler: about Z, then X, then Y) and the mirror into our frame.
#include "drivers/vrchat/vrchat_messages.hpp"

#include <gtest/gtest.h>
#include <lo/lo.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/unity_frame.hpp"

namespace sparsebody {
namespace {

// liblo writes the message (a real OSC encoder, not ours).
std::vector<std::byte> message(const char* address, const char* types, std::vector<float> v) {
  lo_message m = lo_message_new();
  for (std::size_t k = 0; k < std::strlen(types); ++k) {
    if (types[k] == 'f') lo_message_add_float(m, v[k]);
    if (types[k] == 'i') lo_message_add_int32(m, static_cast<int>(v[k]));
  }
  std::size_t size = 0;
  void* data = lo_message_serialise(m, address, nullptr, &size);
  std::vector<std::byte> out(static_cast<const std::byte*>(data),
                             static_cast<const std::byte*>(data) + size);
  std::free(data);
  lo_message_free(m);
  return out;
}

struct Decoded {
  VrchatDecodeResult result;
  DeviceRole role = DeviceRole::head;
  Pose pose;
};

Decoded decode(const std::vector<std::byte>& packet) {
  Decoded d;
  const OscStatus s = read_osc_packet(
      packet, [&](const OscMessage& m) { d.result = decode_vrchat_message(m, d.role, d.pose); });
  EXPECT_TRUE(s.ok());
  return d;
}

void expect_quat(const Quat& q, double w, double x, double y, double z) {
  // q and -q are one rotation.
  const double sign = q.w() * w + q.x() * x + q.y() * y + q.z() * z < 0 ? -1.0 : 1.0;
  EXPECT_NEAR(sign * q.w(), w, 1e-6);
  EXPECT_NEAR(sign * q.x(), x, 1e-6);
  EXPECT_NEAR(sign * q.y(), y, 1e-6);
  EXPECT_NEAR(sign * q.z(), z, 1e-6);
}

TEST(VrchatMessages, HeadPositionIsMirroredInX) {
  const Decoded d =
      decode(message("/tracking/vrsystem/head/pose", "ffffff", {0.25f, 1.5f, -2.0f, 0, 0, 0}));
  ASSERT_EQ(d.result.what, VrchatDecode::pose);
  EXPECT_EQ(d.role, DeviceRole::head);
  EXPECT_NEAR(d.pose.position.x(), -0.25, 1e-6);
  EXPECT_NEAR(d.pose.position.y(), 1.5, 1e-6);
  EXPECT_NEAR(d.pose.position.z(), -2.0, 1e-6);
  expect_quat(d.pose.orientation, 1, 0, 0, 0);
}

TEST(VrchatMessages, EulerAnglesByHand) {
  const double h = std::sqrt(0.5);
  // Yaw 90 about Unity's Y: q_U = (h, 0, h, 0); in our frame (w, x, -y, -z) = (h, 0, -h, 0),
  // which turns our +Z (forward) towards -X: in Unity, towards +X, the avatar's right.
  Decoded d = decode(message("/tracking/vrsystem/leftwrist/pose", "ffffff", {0, 1, 0, 0, 90, 0}));
  ASSERT_EQ(d.result.what, VrchatDecode::pose);
  EXPECT_EQ(d.role, DeviceRole::left_hand);
  expect_quat(d.pose.orientation, h, 0, -h, 0);
  const Vec3 forward = d.pose.orientation * Vec3::UnitZ();
  EXPECT_NEAR(forward.x(), -1.0, 1e-6);

  // Euler (90, 90, 0): Z first (nothing), X by 90, then Y by 90:
  // q_U = qY qX = (h,0,h,0)(h,h,0,0) = (1/2, 1/2, 1/2, -1/2); ours (1/2, 1/2, -1/2, 1/2).
  // Unity's forward (0,0,1) turned by X 90 points down (0,-1,0), and Y leaves it there.
  d = decode(message("/tracking/vrsystem/rightwrist/pose", "ffffff", {0, 1, 0, 90, 90, 0}));
  EXPECT_EQ(d.role, DeviceRole::right_hand);
  expect_quat(d.pose.orientation, 0.5, 0.5, -0.5, 0.5);
  const Vec3 down = d.pose.orientation * Vec3::UnitZ();
  EXPECT_NEAR(down.y(), -1.0, 1e-6);

  // The order matters: (0, 90, 90) is qY qZ = (h,0,h,0)(h,0,0,h) = (1/2, 1/2, 1/2, 1/2).
  d = decode(message("/tracking/vrsystem/head/pose", "ffffff", {0, 1, 0, 0, 90, 90}));
  expect_quat(d.pose.orientation, 0.5, 0.5, -0.5, -0.5);
}

// What the vrchat publisher sends (unity_euler_degrees) decodes back to the same rotation.
TEST(VrchatMessages, RoundTripsThePublishersEuler) {
  for (const Vec3& axis : {Vec3(1, 2, 3), Vec3(-1, 0.5, 0.2), Vec3(0, 1, 0)}) {
    for (const double angle : {0.3, 1.2, 2.9}) {
      const Quat ours(Eigen::AngleAxisd(angle, axis.normalized()));
      const Vec3 e = unity_euler_degrees(to_unity(ours));
      const Decoded d = decode(message("/tracking/vrsystem/head/pose", "ffffff",
                                       {0, 1.6f, 0, static_cast<float>(e.x()),
                                        static_cast<float>(e.y()), static_cast<float>(e.z())}));
      EXPECT_LT(d.pose.orientation.angularDistance(ours), 1e-6) << axis.transpose() << " " << angle;
    }
  }
}

TEST(VrchatMessages, RefusesIgnoresAndCountsTheRest) {
  EXPECT_EQ(decode(message("/tracking/vrsystem/head/pose", "fffff", {0, 1, 0, 0, 0})).result.why,
            VrchatRefusal::bad_arguments);
  EXPECT_EQ(
      decode(message("/tracking/vrsystem/head/pose", "fffffi", {0, 1, 0, 0, 0, 0})).result.why,
      VrchatRefusal::bad_arguments);
  EXPECT_EQ(
      decode(message("/tracking/vrsystem/head/pose", "ffffff", {NAN, 1, 0, 0, 0, 0})).result.why,
      VrchatRefusal::not_finite);
  EXPECT_EQ(
      decode(message("/tracking/vrsystem/head/pose", "ffffff", {2e4f, 1, 0, 0, 0, 0})).result.why,
      VrchatRefusal::too_far);
  EXPECT_EQ(
      decode(message("/tracking/vrsystem/head/pose", "ffffff", {0, 1, 0, 0, 5000, 0})).result.why,
      VrchatRefusal::bad_angle);
  // Surplus arguments are ignored.
  EXPECT_EQ(
      decode(message("/tracking/vrsystem/head/pose", "fffffff", {0, 1, 0, 0, 0, 0, 7})).result.what,
      VrchatDecode::pose);
  EXPECT_EQ(decode(message("/avatar/parameters/VelocityX", "f", {0.5f})).result.what,
            VrchatDecode::ignored);
  EXPECT_EQ(decode(message("/tracking/vrsystem/pose", "f", {0.5f})).result.what,
            VrchatDecode::ignored);
  EXPECT_EQ(decode(message("/VMC/Ext/Hmd/Pos", "f", {0.5f})).result.what, VrchatDecode::unknown);
}

}  // namespace
}  // namespace sparsebody
