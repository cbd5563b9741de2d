// Baseline (c), not learnt: what users get without a model. The pelvis stands under the
// headset facing its yaw, the spine is straight, the head takes the headset's rotation,
// the arms reach the controllers by two-bone IK (elbows bending down), the legs are neutral.
#pragma once

#include <memory>

#include "core/skeleton.hpp"
#include "model/networks.hpp"

namespace sparsebody {

// The stream's skeleton (its arm lengths) reaches the controllers.
std::unique_ptr<PoseNetwork> make_ik_baseline();

}  // namespace sparsebody
