// Where the daemon keeps its state and its status socket when the config does not say:
// systemd's StateDirectory/RuntimeDirectory when run as a service, else the XDG folders
// of the user running it. The command-line tool resolves the socket the same way.
#pragma once

#include <string>

#include "daemon/config.hpp"

namespace sparsebody {

// $STATE_DIRECTORY, else $XDG_STATE_HOME/sparsebody, else ~/.local/state/sparsebody.
std::string state_directory(const DaemonConfig& config);
// config.calibration_file, else <state directory>/calibration.toml.
std::string calibration_path(const DaemonConfig& config);
// config.status_socket, else $RUNTIME_DIRECTORY/status.sock, else
// $XDG_RUNTIME_DIR/sparsebody/status.sock, else /tmp/sparsebody-<uid>/status.sock.
std::string status_socket_path(const DaemonConfig& config);
std::string default_status_socket_path();
// For clients: the system service's socket (/run/sparsebody/status.sock) if it exists,
// else default_status_socket_path().
std::string find_status_socket();

}  // namespace sparsebody
