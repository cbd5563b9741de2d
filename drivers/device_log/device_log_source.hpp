// A device log (drivers/device_log/device_log.hpp) replayed as a device source.
#pragma once

#include <memory>
#include <string>

#include "core/result.hpp"
#include "drivers/recorded_source.hpp"

namespace sparsebody {

// An Error naming the file and line when the log cannot be read.
Result<std::unique_ptr<DeviceSource>> create_device_log_source(const std::string& path,
                                                               const Playback& playback);

}  // namespace sparsebody
