// sparsebodyd's configuration: one TOML file (toml++), validated as a whole. Every mistake
// is one line naming the file, the line and the key, what is wrong and what is allowed, so
// that a user fixes them all in one go. `sparsebodyd --check-config FILE` prints them.
// The commented example is daemon/sparsebodyd.toml.
//
// Rules the fields' comments do not say:
// - Every path in the file (source and recorder paths, calibration.file, state_directory,
//   status_socket, a model given as a path) is resolved against the config file's folder
//   and normalised, so the daemon's working directory never matters. An empty path and a
//   leading '~' (TOML does not expand it) are mistakes. The parser opens nothing but the
//   config file: a missing source file is reported when the daemon opens it, naming `line`.
// - Unknown keys are mistakes (a typo must not silently fall back to a default), and so are
//   keys another kind uses (a demo source's `path`, a bvh recorder's `host`). An explicit
//   value equal to the default is always fine.
// - KEY in a message is a dotted path counted as the user counts: `publish[2].port` is the
//   second [[publish]] table, `publish[1].trackers[3]` the third entry (VRChat tracker 3).
//   LINE is the offending value's line, or the table's for a missing required key; the
//   lines come sorted by LINE. A TOML syntax error is one line "FILE:LINE:COL: TOML
//   syntax: ...", as nothing else can be checked in a file that does not parse. A file
//   without [[source]] is reported on line 1.
// - Two network publishers of the same kind to the same host (as written) and port, two
//   bvh recorders to the same file, or a recorder writing over a source's file, are
//   mistakes. So is a status_socket path longer than a Unix socket address holds (107).
// - model.name is kept as given when it is a shipped name (sparsebody, lstm, avatarposer,
//   ik); a value with a '/' or ending in ".safetensors" is a path; anything else is a
//   mistake (most likely a misspelt name).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/device_sample.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "mocap/length_units.hpp"
#include "pipeline/aligner_config.hpp"
#include "viewer/viewer_port.hpp"

namespace sparsebody {

struct SourceConfig {
  // "device-log", "bvh", "demo": replays and simulations; "hydra", "polhemus", "vmc",
  // "vrchat": live devices (drivers/); "capture": a usbmon capture of a hydra or polhemus,
  // replayed.
  enum class Kind { device_log, bvh, demo, hydra, polhemus, vmc, capture, vrchat };
  Kind kind = Kind::device_log;
  std::string path;  // device-log, bvh, capture: resolved against the config file's folder
  enum class Pace { real_time, as_fast_as_possible };  // "real-time", "as-fast-as-possible"
  Pace pace = Pace::real_time;
  bool loop = true;  // false under as-fast-as-possible, where true is refused (it never ends)
  std::uint64_t seed = 1;  // bvh, demo: the simulated devices' noise
  double demo_seconds = 10.0;  // demo: length of the procedural motion, [2, 600]
  // capture: whose traffic the capture holds, "hydra" or "polhemus".
  Kind driver = Kind::hydra;
  // hydra, polhemus, vmc, capture: which device channel plays which role (`roles = { left =
  // "head" }`): a Hydra's wands "left"/"right", a Polhemus station "1".."16", a VMC sender's
  // serial. Unset: the driver's default (Hydra: the wands are the hands; Polhemus: stations
  // 1-3 are head, left_hand, right_hand; VMC: guessed from one HMD and two controllers). A
  // role of "none" leaves a channel out; with roles given, a channel not named carries none.
  std::vector<std::pair<std::string, std::optional<DeviceRole>>> roles;
  std::string serial;  // hydra, polhemus: which device, when several are plugged in
  std::string host = "127.0.0.1";  // vmc, vrchat: the address to listen on
  std::uint16_t port = 39540;      // vmc: the port (VMC's Performer input); vrchat: OSC, 0 any
  std::uint16_t http_port = 0;     // vrchat: the OSCQuery service's port, 0: any free one
  bool advertise = true;           // vrchat: announce over mDNS, so VRChat finds it
  // hydra, polhemus, capture: where the tracker's base is, replacing the driver's default
  // (a desk in front of the user): its origin in metres, and turned about the world's
  // X, then Y, then Z axes by these degrees after the driver's default axes.
  std::optional<std::array<double, 3>> base_position;
  std::array<double, 3> base_rotation_degrees{};
  int line = 0;  // where the [[source]] table starts, for later errors
};

struct PublisherConfig {
  // "vmc", "vrchat", "osc" send datagrams; "bvh", "json" (JSON Lines), "csv" record a file.
  enum class Kind { vmc, vrchat, osc, bvh, json, csv };
  Kind kind = Kind::vmc;
  std::string host = "127.0.0.1";  // vmc, vrchat, osc: an IPv4/IPv6 address or a host name
  std::uint16_t port = 0;          // the parser fills in default_port(kind) when unset
  std::size_t max_datagram_bytes = 1500;  // vmc, osc: [512, 65507]
  // vrchat: tracker N+1 is trackers[N]; up to 8 joints of core/skeleton.hpp, no repeats.
  // Default (SlimeVR's map): pelvis, left_ankle, right_ankle, left_knee, right_knee,
  // spine3, left_elbow, right_elbow: default_vrchat_trackers(), filled in for vrchat only.
  std::vector<Joint> trackers;
  bool optional_bones = true;  // vmc: send UpperChest and Left/RightShoulder (publish/vmc_publisher.hpp)
  bool head_position = true;   // vrchat: /tracking/trackers/head/position every tick
  bool head_rotation = false;  // vrchat: yaw-only /tracking/trackers/head/rotation
  std::string path;            // recorders: output file, resolved against the config's folder
  // Recorders, not a config key: the daemon never truncates an earlier recording (it
  // numbers the new file instead); `sparsebody replay --out-*` overwrites, as a command does.
  bool overwrite = false;
  LengthUnit unit = LengthUnit::centimetres;  // bvh, not a config key: replay's --out-units
  int line = 0;  // where the [[publish]] table starts, for later errors
};

// bvh, json and csv: the publishers that write a file rather than send datagrams.
constexpr bool records_to_file(PublisherConfig::Kind k) {
  return k == PublisherConfig::Kind::bvh || k == PublisherConfig::Kind::json ||
         k == PublisherConfig::Kind::csv;
}

// [viewer]: the web viewer (docs/viewer.md), on by default, this machine only.
struct ViewerConfig {
  bool enabled = true;
  std::string host = "127.0.0.1";  // an IP address: "0.0.0.0" serves the LAN
  std::uint16_t port = kDefaultViewerPort;  // 0: any free one
  std::string root;                // the page's folder; "": found (viewer/web_root.hpp)
  bool operator==(const ViewerConfig&) const = default;
};

struct DaemonConfig {
  std::string file;  // the config file as given
  // [model]
  std::string model = "sparsebody";  // model.name: a shipped name (sparsebody, lstm, avatarposer, ik) or a resolved path
  int embedding_cadence = 0;         // [0, 60]; 0: the model's own
  int model_line = 0;                // where model.name is (0: not given), for later errors
  // [alignment]: how a tick treats a device that has not reported after it yet
  // (docs/alignment.md). wait: the tick waits for it, about one device period (16 ms p50
  // for 60-90 Hz devices); extrapolate: the tick goes out on time, the device extrapolated
  // up to max_extrapolation_ms ([0, 100]) past its newest sample.
  LatePolicy late_policy = LatePolicy::wait;
  double max_extrapolation_ms = 20.0;
  // [calibration]
  std::string calibration_file;  // calibration.file; "" : <state_directory>/calibration.toml
  // [daemon]
  std::string state_directory;  // "": $STATE_DIRECTORY, else ~/.local/state/sparsebody
  std::string status_socket;    // "": $RUNTIME_DIRECTORY/status.sock, else $XDG_RUNTIME_DIR/sparsebody/status.sock, else /tmp/sparsebody-<uid>/status.sock
  std::string log_level = "info";  // trace, debug, info, warn, error
  ViewerConfig viewer;
  std::vector<SourceConfig> sources;      // [[source]], at least one
  std::vector<PublisherConfig> publishers;  // [[publish]], zero or more
};

// Parses and validates `text` as if read from `file` (for messages and relative paths).
// The Error's message holds one line per mistake, "FILE:LINE: KEY: what; what to do".
Result<DaemonConfig> parse_daemon_config(std::string_view text, const std::string& file);
// Reads `file` first: one line "FILE: cannot open for reading: <the OS's reason>" if it can't.
Result<DaemonConfig> load_daemon_config(const std::string& file);

// `sparsebody decode --role CHANNEL=ROLE`: the same channels and roles as a source's
// `roles` table, for `driver` (hydra, polhemus or vmc); an Error names the bad entry.
Result<std::vector<std::pair<std::string, std::optional<DeviceRole>>>> parse_role_assignments(
    SourceConfig::Kind driver, const std::vector<std::string>& channel_equals_role);

// The config's spellings: "device-log", "real-time", "vrchat", ...
std::string_view to_string(SourceConfig::Kind k);
std::string_view to_string(SourceConfig::Pace p);
std::string_view to_string(PublisherConfig::Kind k);
std::optional<PublisherConfig::Kind> publisher_kind_from_string(std::string_view text);

// 39539 vmc (a VMC Marionette), 9000 vrchat (VRChat's OSC input), 9100 osc; 0 for bvh.
std::uint16_t default_port(PublisherConfig::Kind k);

}  // namespace sparsebody
