// Who may reach the web viewer (docs/security.md): the rules the server applies to each
// request's Host header and each WebSocket's Origin.
#pragma once

#include <string_view>

namespace sparsebody {

// Whether a request's Host header may reach a server listening on `listen_host`: an IP
// literal or "localhost" (with or without a port), and only a loopback one when the server
// listens on loopback. A DNS name is refused: a web page elsewhere could point one at
// 127.0.0.1 (DNS rebinding) and read the server as its own.
bool allowed_view_host(std::string_view host_header, std::string_view listen_host);

// Whether a WebSocket's Origin is the page's own; empty (none, as non-browser clients
// send) is allowed. Another site open in the same browser sends its own Origin.
bool allowed_view_origin(std::string_view origin, std::string_view host_header);

}  // namespace sparsebody
