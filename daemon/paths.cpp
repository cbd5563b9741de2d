#include "daemon/paths.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace sparsebody {

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : "";
}

}  // namespace

std::string state_directory(const DaemonConfig& config) {
  if (!config.state_directory.empty()) return config.state_directory;
  // systemd may list several, separated by colons; the first is ours.
  if (auto d = env("STATE_DIRECTORY"); !d.empty()) return d.substr(0, d.find(':'));
  if (auto d = env("XDG_STATE_HOME"); !d.empty()) return d + "/sparsebody";
  if (auto home = env("HOME"); !home.empty()) return home + "/.local/state/sparsebody";
  return "/tmp/sparsebody-" + std::to_string(getuid()) + "/state";
}

std::string calibration_path(const DaemonConfig& config) {
  if (!config.calibration_file.empty()) return config.calibration_file;
  return state_directory(config) + "/calibration.toml";
}

std::string default_status_socket_path() {
  if (auto d = env("RUNTIME_DIRECTORY"); !d.empty())
    return d.substr(0, d.find(':')) + "/status.sock";
  if (auto d = env("XDG_RUNTIME_DIR"); !d.empty()) return d + "/sparsebody/status.sock";
  return "/tmp/sparsebody-" + std::to_string(getuid()) + "/status.sock";
}

std::string find_status_socket() {
  // The unit's RuntimeDirectory=sparsebody (daemon/systemd/sparsebodyd.service.in).
  const std::string service = "/run/sparsebody/status.sock";
  std::error_code ec;
  if (std::filesystem::exists(service, ec)) return service;
  return default_status_socket_path();
}

std::string status_socket_path(const DaemonConfig& config) {
  return config.status_socket.empty() ? default_status_socket_path() : config.status_socket;
}

}  // namespace sparsebody
