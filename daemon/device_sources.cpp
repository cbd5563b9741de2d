#include "daemon/device_sources.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

#include "drivers/device_log/device_log_source.hpp"
#include "drivers/hydra/hydra_capture.hpp"
#include "drivers/hydra/hydra_source.hpp"
#include "drivers/polhemus/polhemus_capture.hpp"
#include "drivers/polhemus/polhemus_source.hpp"
#include "drivers/recorded_source.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "drivers/vmc_input/vmc_input_source.hpp"
#include "drivers/vrchat/vrchat_source.hpp"
#include "mocap/demo_motion.hpp"
#include "mocap/motion_loader.hpp"

namespace sparsebody {
namespace {

Playback playback_of(const SourceConfig& s) {
  Playback p;
  p.pace = s.pace == SourceConfig::Pace::real_time ? Playback::Pace::real_time
                                                   : Playback::Pace::as_fast_as_possible;
  p.loop = s.loop;
  return p;
}

// The driver's default base, moved and turned as the config says.
BaseFrame placed(BaseFrame frame, const SourceConfig& s) {
  if (s.base_position) frame.base.position = Vec3((*s.base_position)[0], (*s.base_position)[1], (*s.base_position)[2]);
  const auto radians = [](double d) { return d * std::numbers::pi / 180.0; };
  const Quat turn = Quat(Eigen::AngleAxisd(radians(s.base_rotation_degrees[2]), Vec3::UnitZ())) *
                    Quat(Eigen::AngleAxisd(radians(s.base_rotation_degrees[1]), Vec3::UnitY())) *
                    Quat(Eigen::AngleAxisd(radians(s.base_rotation_degrees[0]), Vec3::UnitX()));
  frame.base.orientation = (turn * frame.base.orientation).normalized();
  return frame;
}

HydraOptions hydra_options(const SourceConfig& s) {
  HydraOptions o;
  o.frame = placed(default_hydra_frame(), s);
  if (!s.serial.empty()) o.serial = s.serial;
  if (!s.roles.empty()) {
    // Named wands only, as for Polhemus stations: a wand left out carries no role (so that
    // roles = { left = "right_hand" } cannot leave the right wand a right hand too).
    o.roles = {};
    for (const auto& [channel, role] : s.roles)  // the config checked the channels
      o.roles[channel == "left" ? 0 : 1] = role;
  }
  return o;
}

PolhemusOptions polhemus_options(const SourceConfig& s) {
  PolhemusOptions o;
  o.base = placed(default_polhemus_base_frame(), s);
  if (!s.serial.empty()) o.serial = s.serial;
  if (!s.roles.empty()) {
    // Named stations only: a station the config leaves out carries no role.
    o.station_roles = {};
    for (const auto& [channel, role] : s.roles) {
      int station = 1;
      std::from_chars(channel.data(), channel.data() + channel.size(), station);
      o.station_roles[static_cast<std::size_t>(station - 1)] = role;
    }
  }
  return o;
}

VmcInputOptions vmc_options(const SourceConfig& s) {
  VmcInputOptions o;
  o.host = s.host;
  o.port = s.port;
  for (const auto& [serial, role] : s.roles)
    if (role) o.roles.push_back({serial, *role});
  return o;
}

VrchatSourceOptions vrchat_options(const SourceConfig& s) {
  VrchatSourceOptions o;
  o.host = s.host;
  o.osc_port = s.port;
  o.http_port = s.http_port;
  o.advertise = s.advertise;
  return o;
}

}  // namespace

Result<DecodedCapture> decode_capture(const SourceConfig& s) {
  if (s.driver == SourceConfig::Kind::polhemus) return decode_polhemus_capture(s.path, polhemus_options(s));
  return decode_hydra_capture(s.path, hydra_options(s));
}

Result<std::unique_ptr<DeviceSource>> make_source(const SourceConfig& s) {
  SimulatorSettings sim = default_simulator_settings();
  sim.seed = s.seed;
  switch (s.kind) {
    case SourceConfig::Kind::device_log:
      return create_device_log_source(s.path, playback_of(s));
    case SourceConfig::Kind::bvh: {
      auto motion = load_canonical_motion(s.path);
      if (!motion) return motion.error();
      return create_simulated_source(motion.value().motion, sim, playback_of(s), s.path);
    }
    case SourceConfig::Kind::demo:
      return create_simulated_source(make_demo_motion(s.demo_seconds, 60.0), sim, playback_of(s),
                                     "demo walk-and-reach");
    case SourceConfig::Kind::hydra:
      return create_hydra_source(hydra_options(s));
    case SourceConfig::Kind::polhemus:
      return create_polhemus_source(polhemus_options(s));
    case SourceConfig::Kind::vmc:
      return create_vmc_input_source(vmc_options(s));
    case SourceConfig::Kind::vrchat:
      return create_vrchat_source(vrchat_options(s));
    case SourceConfig::Kind::capture: {
      auto decoded = decode_capture(s);
      if (!decoded) return decoded.error();
      if (decoded.value().samples.empty())
        return Error{s.path + ": the capture's " + std::string(to_string(s.driver)) +
                     " reports hold no pose for any configured role"};
      SourceInfo info;
      info.kind = "capture";
      info.name = s.path;
      return create_recorded_source(std::move(info), std::move(decoded.value().samples), playback_of(s));
    }
  }
  return Error{"unknown source kind"};
}

}  // namespace sparsebody
