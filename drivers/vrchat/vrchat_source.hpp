// VRChat as a device source (docs/vrchat.md): VRChat streams the player's head and wrist
// poses to an OSCQuery app, so a player with only a headset and controllers, on PC or a
// standalone headset, needs no other hardware. sparsebody is that app:
//   - an OSC port (UDP) that receives /tracking/vrsystem/{head,leftwrist,rightwrist}/pose
//     (vrchat_messages.hpp), stamped on the monotonic clock when each datagram is read;
//   - an OSCQuery service (oscquery_service.hpp) whose tree declares those three methods and
//     whose HOST_INFO names the OSC port, which is what makes VRChat send them;
//   - its announcement over mDNS (mdns_announcer.hpp) as _oscjson._tcp and _osc._udp, which
//     is how VRChat finds it.
// The estimated body goes back to VRChat through the vrchat publisher (OSC trackers, in
// the same tracking space, so no alignment step is needed).
//
// Health: reports counts datagrams, decode_errors those that were not OSC or held a refused
// or unknown message. The detail says what VRChat has done (asked for HOST_INFO, sent
// poses, gone silent and for how long), the refusals, and the mDNS state. The source never
// finishes: a VRChat that stops sending makes its devices lost after the tracker's
// lost_after (the daemon then publishes nothing rather than a frozen body), and one that
// starts again is picked up at once.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/result.hpp"
#include "drivers/device_source.hpp"
#include "drivers/live/base_frame.hpp"
#include "drivers/live/live_source.hpp"

namespace sparsebody {

struct VrchatSourceOptions {
  // Where the OSC port and the OSCQuery service listen: 127.0.0.1 for a VRChat on this
  // machine, 0.0.0.0 (or this machine's LAN address) for one on a standalone headset.
  std::string host = "127.0.0.1";
  std::uint16_t osc_port = 0;       // 0: any free port (announced, so VRChat finds it)
  std::uint16_t http_port = 0;      // 0: any free port
  std::string name = "sparsebody";  // the mDNS instance and HOST_INFO's NAME
  bool advertise = true;            // announce over mDNS (avahi-daemon)
  // VRChat's tracking space, converted to ours: identity.
  BaseFrame base;
};

// Binds both ports and starts the OSCQuery service at once: an address or port that cannot
// be had is an Error naming it and what to do. info().kind is "vrchat" and info().name
// "VRChat on OSC HOST:PORT, OSCQuery http://HOST:PORT" with the ports actually bound.
Result<std::unique_ptr<DeviceSource>> create_vrchat_source(const VrchatSourceOptions& options,
                                                           const LiveSourceOptions& live = {});

}  // namespace sparsebody
