// An OSCQuery service (Vidvox's OSCQuery proposal, as VRChat speaks it: docs/vrchat.md):
// an HTTP server that answers GET / with the JSON tree of the OSC methods we receive, GET
// /any/path with that node, and GET /?HOST_INFO with where to send them (our name, OSC
// address and port, UDP). VRChat reads it to decide what to send us: a tree that holds
// /tracking/vrsystem gets the head and wrist poses.
//
// Boost.Beast on a thread of its own, asynchronous, so that a slow or stalled client never
// holds another: a request must arrive within 5 s and fit 8 KiB, with no body; at most 32
// connections at once (more are closed at once, counted). Only GET and HEAD are answered.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace sparsebody {

struct OscQueryMethod {
  std::string path;  // "/tracking/vrsystem/head/pose"
  std::string type;  // OSC type tags, "ffffff"
  std::string description;
};

struct OscQueryOptions {
  std::string host = "127.0.0.1";   // the HTTP server's address: 0.0.0.0 for the LAN
  std::uint16_t port = 0;           // 0: any free port (port() says which)
  std::string name = "sparsebody";  // HOST_INFO's NAME
  // HOST_INFO's OSC_IP and OSC_PORT: where the methods are received. An empty osc_ip is the
  // address each request came in on (right for a server on 0.0.0.0 reached over the LAN).
  std::string osc_ip;
  std::uint16_t osc_port = 0;
  std::vector<OscQueryMethod> methods;  // each written by the client (ACCESS 2)
};

struct OscQueryStats {
  std::uint64_t requests = 0;  // answered, any status
  std::uint64_t not_found = 0;
  std::uint64_t refused = 0;    // malformed, too large, too slow, a method other than GET/HEAD
  std::uint64_t host_info = 0;  // ?HOST_INFO answered: a client is looking
};

// The JSON of the node at `path` ("/" for the whole tree), or "" when there is none.
std::string oscquery_node_json(const std::vector<OscQueryMethod>& methods, const std::string& path);
std::string oscquery_host_info_json(const OscQueryOptions& options, const std::string& osc_ip);

class OscQueryService {
 public:
  // Binds and starts serving; an Error naming the address when it cannot listen.
  static Result<std::unique_ptr<OscQueryService>> start(const OscQueryOptions& options);
  virtual ~OscQueryService() = default;
  virtual std::uint16_t port() const noexcept = 0;
  virtual OscQueryStats stats() const noexcept = 0;
};

}  // namespace sparsebody
