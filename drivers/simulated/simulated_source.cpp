#include "drivers/simulated/simulated_source.hpp"

namespace sparsebody {

std::unique_ptr<DeviceSource> create_simulated_source(const Motion& motion,
                                                      const SimulatorSettings& settings,
                                                      const Playback& playback, std::string name) {
  SourceInfo info;
  info.kind = "simulated";
  info.name = std::move(name);
  info.model = "sparsebody device simulator";
  info.serial = "seed " + std::to_string(settings.seed);
  return create_recorded_source(std::move(info), simulate_devices(motion, settings), playback);
}

}  // namespace sparsebody
