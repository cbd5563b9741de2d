// The WebSocket stream's messages (docs/viewer.md has the protocol): JSON text, one per
// frame. The page reads them in viewer/web/viewer.js.
//   hello        first, once: the skeleton's joints and parents, the devices, the mode
//   tick         per tick: joints (x, y, z each, metres, world frame), devices, latency
//   status       twice a second: the daemon's status (as `sparsebody status --json`) and
//                its text, and this browser's own counts
//   calibration  the answer to the page's {"type": "calibrate"}
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "viewer/view_tick.hpp"

namespace sparsebody {

struct ViewHello {
  std::string mode = "daemon";  // "daemon" (sparsebodyd) or "file" (sparsebody view)
  std::string title;            // what is shown: the model, or the file played
  double rate_hz = 0;
  bool has_truth = false;  // ticks carry the source motion's joints
  bool can_calibrate = false;
};

// What one browser's socket has seen.
struct BrowserCounts {
  int browsers = 0;           // watching now, this one included
  std::uint64_t sent = 0;     // ticks sent to it
  std::uint64_t dropped = 0;  // ticks dropped for it: its socket was not keeping up
};

std::string view_hello_json(const ViewHello& hello);
std::string view_tick_json(const ViewTick& tick);
std::string view_status_json(const nlohmann::json& status, std::string_view text,
                             const BrowserCounts& counts);
std::string view_calibration_json(bool ok, std::string_view message);

// The page's request, or "" for anything else (which is counted and ignored).
std::string parse_view_request(std::string_view text);

}  // namespace sparsebody
