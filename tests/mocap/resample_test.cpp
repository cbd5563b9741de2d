#include "mocap/resample.hpp"

#include <gtest/gtest.h>

#include "core/rotation.hpp"

namespace sparsebody {
namespace {

Motion ramp(double rate, std::size_t frames) {
  Motion m;
  m.frame_rate = rate;
  m.frames.resize(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / rate;
    m.frames[i].root_position = Vec3(t, 2.0 * t, 0.0);
    m.frames[i].local_rotations[index(Joint::left_elbow)] = axis_angle(Vec3::UnitY(), 0.5 * t);
  }
  return m;
}

TEST(Resample, LinearMotionIsExactAtAnyRate) {
  const Motion m = ramp(30.0, 91);  // 3 s
  for (double rate : {60.0, 90.0, 24.0, 30.0, 7.3}) {
    const Motion r = resample_motion(m, rate);
    EXPECT_EQ(r.frame_rate, rate);
    EXPECT_EQ(r.frames.size(), static_cast<std::size_t>(std::floor(3.0 * rate + 1e-6)) + 1) << rate;
    for (std::size_t k = 0; k < r.frames.size(); ++k) {
      const double t = static_cast<double>(k) / rate;
      EXPECT_LT((r.frames[k].root_position - Vec3(t, 2.0 * t, 0.0)).norm(), 1e-9);
      const double angle =
          angle_between(r.frames[k].local_rotations[index(Joint::left_elbow)], Quat::Identity());
      EXPECT_NEAR(angle, 0.5 * t, 1e-9);
    }
  }
}

TEST(Resample, SampleClampsOutsideTheTake) {
  const Motion m = ramp(30.0, 31);
  EXPECT_LT((sample_motion(m, -1.0).root_position).norm(), 1e-12);
  EXPECT_LT((sample_motion(m, 5.0).root_position - Vec3(1.0, 2.0, 0.0)).norm(), 1e-12);
  EXPECT_TRUE(resample_motion(Motion{}, 60.0).frames.empty());
}

}  // namespace
}  // namespace sparsebody
