// Plain OSC for anything that reads OSC (TouchDesigner, Max, Pure Data, a script): every
// joint's world pose in sparsebody's own frame (product.md: right-handed, +Y up, metres,
// quaternion w first), default 127.0.0.1:9100. Each tick, in bundles of at most
// max_datagram_bytes (two at the default 1500), the frame message comes first:
//
//   /sparsebody/frame        ,hhiiiiii tick time (ns, monotonic clock), tick number,
//                                      body valid (every device tracked), stream number,
//                                      calibrated, and each device's state (head, left
//                                      hand, right hand: 0 interpolated, 1 extrapolated,
//                                      2 lost)
//   /sparsebody/joint/<name> ,fffffff  px py pz qw qx qy qz, one per joint (core/skeleton.hpp names)
#pragma once

#include <memory>
#include <string>

#include "publish/publisher.hpp"

namespace sparsebody {

inline constexpr std::uint16_t kOscDefaultPort = 9100;

struct OscOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = kOscDefaultPort;
  std::size_t max_datagram_bytes = 1500;  // [512, 65507]
};

Result<std::unique_ptr<Publisher>> create_osc_publisher(const OscOptions& options);

}  // namespace sparsebody
