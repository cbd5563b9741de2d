// sparsebodyd's control thread: loads the config, runs a Session, serves the status
// socket and talks to systemd (sd_notify READY, RELOADING, STOPPING, STATUS and the
// watchdog, which it pings only while the pipeline thread is making progress).
//   SIGTERM, SIGINT  stop: the pipeline thread ends within a poll period, publishers
//                    close (a BVH recording gets its frame count), exit status 0
//   SIGHUP           reload: the new config and its session are built first; if either
//                    fails, the running one stays and the log says why
// A live calibration's result is saved to the state directory and applied at once.
// Once every source has ended (a replay played once) the daemon exits 0.
#pragma once

#include <string>

namespace sparsebody {

// Runs until stopped; returns the process exit status (0 stopped or finished, 1 could not
// start, 2 invalid config).
int run_service(const std::string& config_file);

}  // namespace sparsebody
