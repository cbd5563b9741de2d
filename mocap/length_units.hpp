// Length units of mocap files, and their detection from the skeleton's size.
#pragma once

#include <optional>
#include <string_view>

#include "mocap/bvh_document.hpp"

namespace sparsebody {

enum class LengthUnit { metres, centimetres, millimetres, inches, cmu };

// `cmu` is the unit of the CMU ASF/AMC conversions (cgspeed BVH): inches / 0.45.
double metres_per_unit(LengthUnit u);
std::string_view unit_name(LengthUnit u);
std::optional<LengthUnit> unit_from_name(std::string_view name);  // m, cm, mm, in, cmu

// Longest bone path through the skeleton (a fingertip-to-toe span, close to stature
// for any pose), in file units. Joints whose position channels move over time carry
// the world translation, so their translation is not counted as a bone.
double skeleton_span(const BvhDocument& doc);

// The unit that makes skeleton_span closest to a typical adult's 1.8 m span.
LengthUnit detect_units(const BvhDocument& doc);

}  // namespace sparsebody
