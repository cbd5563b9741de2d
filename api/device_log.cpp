#include "sparsebody/device_log.hpp"

#include "api/convert.hpp"
#include "drivers/device_log/device_log.hpp"

namespace sparsebody::api {

namespace {

Result<std::vector<Sample>> to_api(sparsebody::Result<std::vector<DeviceSample>> parsed) {
  if (!parsed) return api_error(ErrorCode::device_log, parsed.error());
  std::vector<Sample> out;
  out.reserve(parsed.value().size());
  for (const DeviceSample& s : parsed.value()) out.push_back(api::to_api(s));
  return out;
}

}  // namespace

Result<std::vector<Sample>> read_device_log(const std::string& path) {
  return guarded(ErrorCode::device_log, "read_device_log",
                 [&] { return to_api(sparsebody::read_device_log(path)); });
}

Result<std::vector<Sample>> parse_device_log(std::string_view text, std::string_view name) {
  return guarded(ErrorCode::device_log, "parse_device_log",
                 [&] { return to_api(sparsebody::parse_device_log(text, name)); });
}

Status write_device_log(const std::string& path, const std::vector<Sample>& samples) {
  return guarded(ErrorCode::device_log, "write_device_log", [&]() -> Status {
    std::vector<DeviceSample> internal;
    internal.reserve(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!valid_device(samples[i].device))
        return Error{ErrorCode::invalid_argument,
                     path + ": sample " + std::to_string(i) + " names no device"};
      internal.push_back(to_internal(samples[i]));
    }
    const auto written = sparsebody::write_device_log(path, internal);
    if (!written) return api_error(ErrorCode::device_log, written.error());
    return Ok{};
  });
}

}  // namespace sparsebody::api
