// Calibration: the user's proportions from what the devices see. Headset height while
// standing gives the stature; controllers held out in a T-pose give the arm span. The
// canonical skeleton is scaled from them, and the result is saved and reused.
//
// Estimation is online and allocation-free (fixed histograms), so the daemon can feed it
// live ticks; offline it is fed the ticks of a log.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "pipeline/aligned_frame.hpp"

namespace sparsebody {

struct Calibration {
  double headset_height_m = 0.0;   // standing headset height above the floor (y = 0)
  double controller_span_m = 0.0;  // controller-to-controller distance in a T-pose
  bool span_measured = false;      // false: no T-pose seen, span derived from height
  std::uint64_t tpose_ticks = 0;   // ticks that counted as a T-pose
  Skeleton skeleton;
};

// Height of the canonical skeleton's lowest (foot) joint above the floor when standing.
inline constexpr double kFootJointHeight = 0.03;

// The standard skeleton scaled so that, standing, the headset (mounted at
// default_device_offset) is at `headset_height_m`; if `controller_span_m` > 0 the arms
// are scaled so that the controllers are that far apart in a T-pose.
Skeleton skeleton_for(double headset_height_m, double controller_span_m);

// T-pose controller span of a skeleton, for the default device mounting.
double tpose_controller_span(const Skeleton& skeleton);

class CalibrationEstimator {
 public:
  void add(const AlignedFrame& frame);

  // Error when too little standing data was seen to trust a height.
  Result<Calibration> result() const;
  std::uint64_t frames() const { return frames_; }
  std::uint64_t tpose_frames() const { return span_count_; }

 private:
  static constexpr std::size_t kBins = 3000;  // 1 mm bins, 0 to 3 m
  std::array<std::uint32_t, kBins> height_{};
  std::array<std::uint32_t, kBins> span_{};
  std::uint64_t frames_ = 0;
  std::uint64_t height_count_ = 0;
  std::uint64_t span_count_ = 0;
};

Status save_calibration(const std::string& path, const Calibration& c);
Result<Calibration> load_calibration(const std::string& path);

}  // namespace sparsebody
