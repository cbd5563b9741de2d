// The web viewer's default port: sparsebodyd's [viewer] port (daemon/config.hpp). `sparsebody
// view` takes the next one, so that it runs beside the daemon.
#pragma once

#include <cstdint>

namespace sparsebody {

inline constexpr std::uint16_t kDefaultViewerPort = 39545;
inline constexpr std::uint16_t kDefaultFileViewerPort = 39546;

}  // namespace sparsebody
