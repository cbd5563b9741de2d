#include "mocap/motion_loader.hpp"

#include <cmath>

#include "mocap/bvh_reader.hpp"
#include "mocap/resample.hpp"

namespace sparsebody {

Result<RetargetResult> load_canonical_motion(const std::string& bvh_path,
                                             const MotionLoadOptions& options) {
  if (options.rate_hz && !(std::isfinite(*options.rate_hz) && *options.rate_hz > 0.0))
    return Error{"the resampling rate must be a positive number of frames per second"};
  auto doc = read_bvh_file(bvh_path);
  if (!doc) return doc.error();
  auto result = retarget_to_canonical(doc.value(), options.retarget);
  if (!result) return result.error();
  if (options.rate_hz)
    result.value().motion = resample_motion(result.value().motion, *options.rate_hz);
  return result;
}

}  // namespace sparsebody
