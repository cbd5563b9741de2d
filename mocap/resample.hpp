// Resampling canonical motion to another frame rate (slerp rotations, lerp root).
#pragma once

#include "core/motion.hpp"

namespace sparsebody {

// Interpolated pose at time t seconds from the first frame (clamped to the take).
MotionFrame sample_motion(const Motion& motion, double t_seconds);

// Frames at k / rate for every k with k / rate within the take.
Motion resample_motion(const Motion& motion, double rate_hz);

}  // namespace sparsebody
