#include "drivers/device_log/device_log_source.hpp"

#include "drivers/device_log/device_log.hpp"

namespace sparsebody {

Result<std::unique_ptr<DeviceSource>> create_device_log_source(const std::string& path,
                                                               const Playback& playback) {
  auto samples = read_device_log(path);
  if (!samples) return samples.error();
  SourceInfo info;
  info.kind = "device-log";
  info.name = path;
  return create_recorded_source(std::move(info), std::move(samples.value()), playback);
}

}  // namespace sparsebody
