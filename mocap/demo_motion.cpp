#include "mocap/demo_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rotation.hpp"

namespace sparsebody {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double smoothstep(double a, double b, double t) {
  const double u = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

Quat rx(double deg) {
  return axis_angle(Vec3::UnitX(), deg * kDeg);
}
Quat ry(double deg) {
  return axis_angle(Vec3::UnitY(), deg * kDeg);
}
Quat rz(double deg) {
  return axis_angle(Vec3::UnitZ(), deg * kDeg);
}

}  // namespace

Motion make_demo_motion(double seconds, double frame_rate) {
  Motion m;
  m.skeleton = Skeleton::standard().scaled_to_head_height(1.52);
  m.frame_rate = frame_rate;
  const auto rest = m.skeleton.rest_positions();
  const double pelvis_height =
      -std::min(rest[index(Joint::left_foot)].y(), rest[index(Joint::left_ankle)].y()) + 0.02;
  const double walk_end = 0.55 * seconds;  // walking until here, then standing
  const double reach_start = 0.6 * seconds;
  const double reach_end = 0.95 * seconds;
  constexpr double kStepHz = 0.9;  // gait cycles per second
  constexpr double kSpeed = 1.1;   // metres per second
  const auto count = static_cast<std::size_t>(std::floor(seconds * frame_rate)) + 1;
  m.frames.resize(count);
  double z = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / frame_rate;
    const double walking = 1.0 - smoothstep(walk_end - 0.8, walk_end, t);
    // Reach: rises, holds, lowers; 0..1.
    const double reach = smoothstep(reach_start, reach_start + 1.0, t) *
                         (1.0 - smoothstep(reach_end - 1.0, reach_end, t));
    const double phase = 2.0 * std::numbers::pi * kStepHz * t;
    const double s = std::sin(phase);
    if (i > 0) z += kSpeed * walking / frame_rate;
    MotionFrame& f = m.frames[i];
    f.root_position = Vec3(0.02 * walking * std::sin(phase),
                           pelvis_height - 0.015 * walking * std::abs(std::cos(phase)), z);
    auto& r = f.local_rotations;
    r[index(Joint::pelvis)] = ry(6.0 * walking * s);
    r[index(Joint::spine1)] = ry(-3.0 * walking * s) * rx(3.0 * reach);
    r[index(Joint::spine3)] = ry(-3.0 * walking * s);
    // Hips flex forward with a negative X rotation; knees bend with a positive one.
    r[index(Joint::left_hip)] = rx(-25.0 * walking * s);
    r[index(Joint::right_hip)] = rx(25.0 * walking * s);
    r[index(Joint::left_knee)] = rx(35.0 * walking * std::max(0.0, std::sin(phase + 1.2)) + 3.0);
    r[index(Joint::right_knee)] = rx(35.0 * walking * std::max(0.0, -std::sin(phase + 1.2)) + 3.0);
    r[index(Joint::left_ankle)] = rx(-10.0 * walking * std::cos(phase));
    r[index(Joint::right_ankle)] = rx(10.0 * walking * std::cos(phase));
    // Arms hang (about -Z for the left, +Z for the right) and swing against the legs;
    // the right arm lifts forward and up for the reach.
    r[index(Joint::left_shoulder)] = rx(20.0 * walking * s) * rz(-75.0);
    const double lift = 110.0 * reach;
    r[index(Joint::right_shoulder)] = rx(-20.0 * walking * s - lift) * rz(75.0 - 20.0 * reach);
    r[index(Joint::left_elbow)] = ry(20.0 + 10.0 * walking * (1.0 + s));
    r[index(Joint::right_elbow)] = ry(-20.0 - 10.0 * walking * (1.0 - s) + 15.0 * reach);
    r[index(Joint::right_wrist)] = rx(-15.0 * reach);
    // The head looks where the hand goes.
    r[index(Joint::neck)] = rx(-8.0 * reach);
    r[index(Joint::head)] = rx(-12.0 * reach) * ry(-10.0 * reach + 4.0 * walking * s);
  }
  return m;
}

}  // namespace sparsebody
