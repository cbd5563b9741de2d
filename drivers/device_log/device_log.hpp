// The device log: sparsebody's plain replay format (product.md).
//   t_ns,device,px,py,pz,qw,qx,qy,qz
// one sample per line, device in {head, left_hand, right_hand}, metres, unit
// quaternion written w first. Values are written with round-trip precision.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/device_sample.hpp"
#include "core/result.hpp"

namespace sparsebody {

inline constexpr std::string_view kDeviceLogHeader = "t_ns,device,px,py,pz,qw,qx,qy,qz";

std::string format_device_log(std::span<const DeviceSample> samples);
Status write_device_log(const std::string& path, std::span<const DeviceSample> samples);

// Any malformed line is an Error naming the source and line. Blank lines are skipped.
Result<std::vector<DeviceSample>> parse_device_log(std::string_view text, std::string_view source);
Result<std::vector<DeviceSample>> read_device_log(const std::string& path);

}  // namespace sparsebody
