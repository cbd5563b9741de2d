#include "drivers/simulated/device_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "mocap/demo_motion.hpp"

namespace sparsebody {
namespace {

SimulatorSettings exact_settings() {
  SimulatorSettings s = default_simulator_settings();
  for (auto& d : s.devices) {
    d.position_noise_m = 0.0;
    d.rotation_noise_rad = 0.0;
    d.jitter_ns = 0.0;
    d.dropout_fraction = 0.0;
  }
  return s;
}

std::vector<DeviceSample> of(const std::vector<DeviceSample>& all, DeviceRole role) {
  std::vector<DeviceSample> out;
  for (const auto& s : all)
    if (s.device == role) out.push_back(s);
  return out;
}

const Motion& motion() {
  static const Motion m = make_demo_motion(30.0, 60.0);
  return m;
}

TEST(DeviceSimulator, RatesAndPhasesFollowTheSettings) {
  SimulatorSettings s = exact_settings();
  s.devices[0].rate_hz = 72.0;
  s.devices[1].rate_hz = 60.0;
  s.devices[2].rate_hz = 50.0;
  const auto all = simulate_devices(motion(), s);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const auto samples = of(all, static_cast<DeviceRole>(d));
    const double rate = s.devices[d].rate_hz;
    EXPECT_NEAR(static_cast<double>(samples.size()), 30.0 * rate, 1.0);
    const TimeNs period = period_ns(rate);
    for (std::size_t k = 1; k < samples.size(); ++k)
      EXPECT_NEAR(static_cast<double>(samples[k].t_ns - samples[k - 1].t_ns),
                  static_cast<double>(period), 2.0);
  }
  // Not phase-locked: the devices start at different offsets within their periods.
  EXPECT_NE(of(all, DeviceRole::left_hand)[0].t_ns, of(all, DeviceRole::right_hand)[0].t_ns);
  for (std::size_t k = 1; k < all.size(); ++k) EXPECT_LE(all[k - 1].t_ns, all[k].t_ns);
}

TEST(DeviceSimulator, ExactPosesAreTheJointPosesTimesTheMountingOffset) {
  const SimulatorSettings s = exact_settings();
  const auto all = simulate_devices(motion(), s);
  for (const auto& sample : all) {
    const double t = ns_to_seconds(sample.t_ns);
    const double u = t * motion().frame_rate;
    const auto i = static_cast<std::size_t>(u);
    if (std::abs(u - static_cast<double>(i)) > 1e-3) continue;  // only check on frames
    const JointPoses fk = forward_kinematics(motion().skeleton, motion().frames[i]);
    const Pose want =
        fk[index(device_joint(sample.device))] * s.devices[index(sample.device)].offset;
    EXPECT_LT((sample.pose.position - want.position).norm(), 1e-3);
  }
  // The headset sits ahead of the head joint (the face points +Z at the start).
  const JointPoses fk0 = forward_kinematics(motion().skeleton, motion().frames[0]);
  const auto head = of(all, DeviceRole::head);
  EXPECT_GT(head[0].pose.position.z() - fk0[index(Joint::head)].position.z(), 0.08);
}

TEST(DeviceSimulator, JitterNoiseAndDropoutsMatchTheirSettingsStatistically) {
  SimulatorSettings exact = exact_settings();
  SimulatorSettings noisy = exact;
  for (auto& d : noisy.devices) {
    d.position_noise_m = 0.004;
    d.rotation_noise_rad = 1.0 * std::numbers::pi / 180.0;
    d.jitter_ns = 2e6;
  }
  const auto a = simulate_devices(motion(), exact);
  const auto b = simulate_devices(motion(), noisy);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const auto ea = of(a, static_cast<DeviceRole>(d));
    const auto eb = of(b, static_cast<DeviceRole>(d));
    ASSERT_EQ(ea.size(), eb.size());
    double dt2 = 0, dp2 = 0, dr2 = 0;
    for (std::size_t k = 0; k < ea.size(); ++k) {
      dt2 += std::pow(static_cast<double>(eb[k].t_ns - ea[k].t_ns), 2);
      dp2 += (eb[k].pose.position - ea[k].pose.position).squaredNorm() / 3.0;
      const Eigen::AngleAxisd aa(ea[k].pose.orientation.conjugate() * eb[k].pose.orientation);
      dr2 += std::pow(aa.angle(), 2) / 3.0;
    }
    const double n = static_cast<double>(ea.size());
    EXPECT_NEAR(std::sqrt(dt2 / n), 2e6, 0.1 * 2e6) << d;
    EXPECT_NEAR(std::sqrt(dp2 / n), 0.004, 0.1 * 0.004) << d;
    EXPECT_NEAR(std::sqrt(dr2 / n), std::numbers::pi / 180.0, 0.1 * std::numbers::pi / 180.0) << d;
  }

  SimulatorSettings dropping = exact;
  for (auto& d : dropping.devices) {
    d.dropout_fraction = 0.05;
    d.dropout_mean_samples = 4.0;
  }
  const auto c = simulate_devices(motion(), dropping);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const auto full = of(a, static_cast<DeviceRole>(d));
    const auto kept = of(c, static_cast<DeviceRole>(d));
    const double lost = 1.0 - static_cast<double>(kept.size()) / static_cast<double>(full.size());
    EXPECT_NEAR(lost, 0.05, 0.02) << d;
    // Mean burst length from the gaps in the kept timestamps.
    const double period = 1e9 / dropping.devices[d].rate_hz;
    double missing = 0, bursts = 0;
    for (std::size_t k = 1; k < kept.size(); ++k) {
      const double gap =
          std::round(static_cast<double>(kept[k].t_ns - kept[k - 1].t_ns) / period) - 1;
      if (gap > 0) {
        missing += gap;
        ++bursts;
      }
    }
    EXPECT_NEAR(missing / bursts, 4.0, 1.2) << d;
  }
}

TEST(DeviceSimulator, ClockOffsetShiftsOnlyItsDevice) {
  SimulatorSettings s = exact_settings();
  const auto a = simulate_devices(motion(), s);
  s.devices[index(DeviceRole::left_hand)].clock_offset_ns = 25e6;
  const auto b = simulate_devices(motion(), s);
  EXPECT_EQ(of(b, DeviceRole::left_hand)[3].t_ns - of(a, DeviceRole::left_hand)[3].t_ns,
            25'000'000);
  EXPECT_EQ(of(b, DeviceRole::head)[3].t_ns, of(a, DeviceRole::head)[3].t_ns);
}

TEST(DeviceSimulator, SeededAndDeterministic) {
  SimulatorSettings s = default_simulator_settings();
  s.seed = 42;
  const auto a = simulate_devices(motion(), s);
  const auto b = simulate_devices(motion(), s);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t_ns, b[k].t_ns);
    EXPECT_EQ(a[k].pose.position, b[k].pose.position);
  }
  s.seed = 43;
  const auto c = simulate_devices(motion(), s);
  EXPECT_NE(a[0].t_ns, c[0].t_ns);
}

TEST(DeviceSimulator, TimestampsPerDeviceStayStrictlyIncreasingUnderHeavyJitter) {
  SimulatorSettings s = exact_settings();
  for (auto& d : s.devices) d.jitter_ns = 50e6;  // far more than a period
  const auto all = simulate_devices(motion(), s);
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    const auto samples = of(all, static_cast<DeviceRole>(d));
    for (std::size_t k = 1; k < samples.size(); ++k)
      EXPECT_LT(samples[k - 1].t_ns, samples[k].t_ns);
  }
}

}  // namespace
}  // namespace sparsebody
