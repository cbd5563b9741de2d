// Joint-name tables mapping source skeletons onto the canonical 22 joints. Kept as
// data: adding a scheme is adding one table in naming_schemes.cpp.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "core/skeleton.hpp"

namespace sparsebody {

struct NamingScheme {
  std::string_view name;
  std::string_view description;
  // Source joint name per canonical joint; alternatives separated by '|'; empty when
  // the scheme has no such joint (it is then filled in, see retarget.hpp). Matching
  // ignores case and any namespace prefix ending in ':' (e.g. "mixamorig:").
  std::array<std::string_view, kJointCount> source_names;
  // True when the source's zero-rotation frames are the canonical T-pose frames
  // (files written by sparsebody itself).
  bool canonical_frames = false;
};

std::span<const NamingScheme> naming_schemes();

// Canonical joints every source must provide; the rest can be filled in.
bool joint_is_required(Joint j);

// Source name with any "namespace:" prefix removed, lower-cased.
std::string normalised_joint_name(std::string_view name);

}  // namespace sparsebody
