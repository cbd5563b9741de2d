// Retargeting a parsed BVH onto the canonical skeleton.
//
// What is kept: the world positions of the source's head and wrists (what the devices
// see) and the world orientations of mapped joints, up to one constant per joint that
// aligns the source's bone frames with the canonical T-pose frames. The canonical bone
// lengths are the source's. Canonical joints with no source joint are filled in: a
// missing spine, neck or collar joint sits on the line between its mapped neighbours
// with its parent's orientation; a missing foot (toe) joint sits where the standard
// skeleton's foot would be, scaled to the subject's shin. docs/retargeting.md has the
// details of the frame alignment.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"
#include "mocap/bvh_document.hpp"
#include "mocap/length_units.hpp"

namespace sparsebody {

struct RetargetOptions {
  std::optional<LengthUnit> unit;     // default: detect_units()
  std::optional<std::string> scheme;  // default: the best-matching naming scheme
};

enum class RestAlignment {
  canonical,    // the file's zero-rotation frames already are canonical frames
  tpose,        // the file's rest skeleton is a T-pose: align frames on it
  from_motion,  // align frames on body geometry averaged over the whole take
};

struct RetargetReport {
  std::string scheme;
  LengthUnit unit = LengthUnit::centimetres;
  RestAlignment alignment = RestAlignment::from_motion;
  std::vector<Joint> filled;        // canonical joints with no source joint
  double max_effector_error_m = 0;  // head and wrists, canonical FK vs source
};

struct RetargetResult {
  Motion motion;
  RetargetReport report;
};

Result<RetargetResult> retarget_to_canonical(const BvhDocument& doc,
                                             const RetargetOptions& options = {});

// Which naming scheme maps this document, or an Error listing what could not be mapped.
Result<std::string> detect_naming_scheme(const BvhDocument& doc);

}  // namespace sparsebody
