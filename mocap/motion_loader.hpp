// The path from a BVH file to canonical motion that every command shares: parse,
// retarget, and optionally resample.
#pragma once

#include <optional>
#include <string>

#include "mocap/retarget.hpp"

namespace sparsebody {

struct MotionLoadOptions {
  RetargetOptions retarget;
  std::optional<double> rate_hz;  // resample to this rate; default: the file's own
};

Result<RetargetResult> load_canonical_motion(const std::string& bvh_path,
                                             const MotionLoadOptions& options = {});

}  // namespace sparsebody
