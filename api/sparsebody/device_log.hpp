// The device log, sparsebody's plain replay format (docs/device-log.md):
//   t_ns,device,px,py,pz,qw,qx,qy,qz
// one sample per line after that header; device is head, left_hand or right_hand.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sparsebody/export.hpp"
#include "sparsebody/result.hpp"
#include "sparsebody/sample.hpp"

namespace sparsebody::api {

// An Error (ErrorCode::device_log) naming the file and line of the first malformed line.
SPARSEBODY_API Result<std::vector<Sample>> read_device_log(const std::string& path);
// The same for text already in memory; `name` is what the error messages call it.
SPARSEBODY_API Result<std::vector<Sample>> parse_device_log(std::string_view text,
                                                            std::string_view name);
// Writes samples as a device log, at round-trip precision.
SPARSEBODY_API Status write_device_log(const std::string& path, const std::vector<Sample>& samples);

}  // namespace sparsebody::api
