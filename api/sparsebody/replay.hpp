// A recording replayed through a tracker as fast as possible, by the offline rule of
// docs/alignment.md: the ticks from the first instant all three devices have a sample to
// the last one they all cover, every device interpolated. What `sparsebody replay --log`
// computes, tick for tick; the function for tests that assert on the body a recording gives.
#pragma once

#include <cstdint>
#include <vector>

#include "sparsebody/body.hpp"
#include "sparsebody/export.hpp"
#include "sparsebody/model.hpp"
#include "sparsebody/result.hpp"
#include "sparsebody/sample.hpp"
#include "sparsebody/tracker.hpp"

namespace sparsebody::api {

struct ReplayOptions {
  // Measure the user from the whole recording first and draw the body on that skeleton
  // (what `sparsebody replay --log` does); false: settings.skeleton as given.
  bool calibrate = true;
  TrackerSettings settings;  // its timing must be wait_for_samples
};

struct Replay {
  std::vector<Body> bodies;  // one per tick
  Skeleton skeleton;         // the skeleton they were drawn on
  TrackerCounts counts;
};

// `samples` in recorded order (each device's times increasing, as a log has them). An
// Error when the settings are out of range, the calibration fails, or no tick is covered.
SPARSEBODY_API Result<Replay> replay(const Model& model, const std::vector<Sample>& samples,
                                     const ReplayOptions& options = {});

}  // namespace sparsebody::api
