// IP address literals: what a server's listening host and a browser's Host must be for
// the daemon's own servers (docs/security.md), as opposed to names, which resolve to
// anything.
#pragma once

#include <string_view>

namespace sparsebody {

// "127.0.0.1", "0.0.0.0", "::1", "fe80::1": true; "localhost", "pc.local", "": false.
bool is_ip_address(std::string_view text);
// 127.0.0.0/8 and ::1 (also as ::ffff:127.x.y.z).
bool is_loopback_address(std::string_view text);

}  // namespace sparsebody
