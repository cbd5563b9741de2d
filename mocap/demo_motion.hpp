// A procedural walk-and-reach on the standard skeleton, so demos and tests have motion
// without any mocap data: walks forward (+Z) with a swinging gait, stops, reaches up
// and forward with the right hand while the head follows it, then returns.
#pragma once

#include "core/motion.hpp"

namespace sparsebody {

Motion make_demo_motion(double seconds = 10.0, double frame_rate = 60.0);

}  // namespace sparsebody
