// The daemon's log: spdlog to stderr, or to the journal (with priorities) when systemd
// started us with stderr connected to it ($JOURNAL_STREAM).
#pragma once

#include <string>

#include "core/result.hpp"

namespace sparsebody {

// An Error for a level that is not trace, debug, info, warn or error.
Status set_up_logging(const std::string& level);

}  // namespace sparsebody
