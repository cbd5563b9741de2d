// The input of `replay` and `view`: a BVH seen through simulated devices (the subject's own
// skeleton, and its motion as the truth beside the estimate), or a device log (the
// skeleton calibrated on the whole log first).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "cli/command.hpp"
#include "core/skeleton.hpp"
#include "drivers/recorded_source.hpp"

namespace sparsebody::cli {

struct ReplayInput {
  std::unique_ptr<DeviceSource> source;
  Skeleton skeleton;
  std::string skeleton_from;  // for the summary line
  std::optional<Motion> truth;  // a BVH's motion on its canonical skeleton
};

// Exactly one of `bvh` and `log`.
Result<ReplayInput> open_replay_input(const std::string& bvh, const std::string& log,
                                      const BvhInputOptions& input, std::uint64_t seed,
                                      const Playback& playback);

}  // namespace sparsebody::cli
