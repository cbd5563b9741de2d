// Simulated headset and controllers as a device source: what drivers/simulated/
// device_simulator.hpp computes for a motion, played back (drivers/recorded_source.hpp).
// The CI stand-in for hardware and the demo's devices.
#pragma once

#include <memory>
#include <string>

#include "drivers/recorded_source.hpp"
#include "drivers/simulated/device_simulator.hpp"

namespace sparsebody {

std::unique_ptr<DeviceSource> create_simulated_source(const Motion& motion,
                                                      const SimulatorSettings& settings,
                                                      const Playback& playback,
                                                      std::string name = "simulated devices");

}  // namespace sparsebody
