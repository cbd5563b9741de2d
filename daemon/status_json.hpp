// The status interface's reply: what `sparsebody status` prints and the web viewer reads.
#pragma once

#include <nlohmann/json.hpp>

#include "daemon/session.hpp"

namespace sparsebody {

// `calibration_message`: what became of the newest live calibration ("" before one).
nlohmann::json status_json(const Session& session, const SessionSnapshot& s,
                           const std::string& calibration_message = "");

// The same for a person: a few lines, what a user checks first (is each device seen, is
// the output going out) at the top.
std::string format_status(const nlohmann::json& status);

}  // namespace sparsebody
