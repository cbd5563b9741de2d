// The status interface's reply: what `sparsebody status` prints and the web viewer reads.
#pragma once

#include <nlohmann/json.hpp>

#include "daemon/session.hpp"

namespace sparsebody {

// What became of the newest live calibration, once the daemon has dealt with its result.
struct CalibrationOutcome {
  std::string result;   // "" (none yet, or still running), "applied", "not_saved", "failed"
  std::string message;  // where it was saved, or why not
};

nlohmann::json status_json(const Session& session, const SessionSnapshot& s,
                           const CalibrationOutcome& calibration = {});

// The same for a person: a few lines, what a user checks first (is each device seen, is
// the output going out) at the top.
std::string format_status(const nlohmann::json& status);

}  // namespace sparsebody
