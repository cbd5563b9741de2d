// libsparsebody: full-body tracking from a headset and two controllers. The whole public
// API; docs/library.md describes it.
#pragma once

#include "sparsebody/body.hpp"
#include "sparsebody/device_log.hpp"
#include "sparsebody/geometry.hpp"
#include "sparsebody/model.hpp"
#include "sparsebody/replay.hpp"
#include "sparsebody/result.hpp"
#include "sparsebody/sample.hpp"
#include "sparsebody/tracker.hpp"
#include "sparsebody/version.hpp"
