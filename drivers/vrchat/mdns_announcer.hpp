// Announces services over mDNS/DNS-SD through the system's avahi-daemon (avahi's client
// library, over D-Bus): VRChat finds an OSCQuery app by browsing for _oscjson._tcp (its
// HTTP server) and _osc._udp (its OSC port) on the local network.
//
// Never fatal: without a running avahi-daemon the announcer waits for one (avahi's
// AVAHI_CLIENT_NO_FAIL), announces as soon as it runs, and announces again when it
// restarts; state() says which, because VRChat cannot find us without it. A name already
// taken on the network is replaced by avahi's alternative ("sparsebody #2").
//
// `address`: the services are reached at this IPv4 address (127.0.0.1 for services that
// listen on loopback only), announced under a host name of their own
// ("<host>-sparsebody.local"), as VRCFaceTracking does; empty: at this machine's own
// addresses. avahi's own thread runs the callbacks; every method can be called from any
// thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/fixed_text.hpp"

namespace sparsebody {

struct MdnsService {
  std::string type;  // "_oscjson._tcp", "_osc._udp"
  std::uint16_t port = 0;
};

class MdnsAnnouncer {
 public:
  // `name` is the instance name every service is announced under.
  static std::unique_ptr<MdnsAnnouncer> start(const std::string& name,
                                              std::vector<MdnsService> services,
                                              const std::string& address = {});
  virtual ~MdnsAnnouncer() = default;
  // "announced as NAME", "waiting for avahi-daemon ...", "failed: ...".
  virtual std::string state() const = 0;
  // True once every service is established on the network.
  virtual bool announced() const = 0;
  // state() into a fixed buffer: for a health detail, without allocating.
  virtual void describe(FixedText<>& out) const = 0;
};

}  // namespace sparsebody
