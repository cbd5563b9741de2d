// Simulated headset and controllers: what the three devices of a real user would
// report for a canonical motion, with each device's own rate, phase, mounting offset,
// noise, timestamp jitter, dropouts and clock offset. Seeded and deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/device_mounting.hpp"
#include "core/device_sample.hpp"
#include "core/motion.hpp"

namespace sparsebody {

struct DeviceSimSettings {
  double rate_hz = 60.0;
  Pose offset;                        // device pose in its joint's frame
  double position_noise_m = 0.0;      // std dev per axis
  double rotation_noise_rad = 0.0;    // std dev per axis of the rotation vector
  double jitter_ns = 0.0;             // std dev of reported timestamp vs true sample time
  double dropout_fraction = 0.0;      // long-run fraction of samples lost
  double dropout_mean_samples = 3.0;  // mean length of a dropout burst, in samples
  double clock_offset_ns = 0.0;       // added to every reported timestamp
};

struct SimulatorSettings {
  std::array<DeviceSimSettings, kDeviceCount> devices;
  std::uint64_t seed = 1;
};

// Head 90 Hz, hands 60 Hz; devices mounted at default_device_offset(); 1 mm and 0.5
// degree noise, 1 ms timestamp jitter, 0.2 % dropouts in bursts of 3, no clock offset.
SimulatorSettings default_simulator_settings();

// Samples ordered by reported time. Jitter is limited to +-0.45 of a period so that a
// device's own timestamps stay strictly increasing.
std::vector<DeviceSample> simulate_devices(const Motion& motion, const SimulatorSettings& settings);

}  // namespace sparsebody
