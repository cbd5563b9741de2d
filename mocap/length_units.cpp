#include "mocap/length_units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sparsebody {

double metres_per_unit(LengthUnit u) {
  switch (u) {
    case LengthUnit::metres:
      return 1.0;
    case LengthUnit::centimetres:
      return 0.01;
    case LengthUnit::millimetres:
      return 0.001;
    case LengthUnit::inches:
      return 0.0254;
    case LengthUnit::cmu:
      return 0.0254 / 0.45;
  }
  return 1.0;
}

std::string_view unit_name(LengthUnit u) {
  switch (u) {
    case LengthUnit::metres:
      return "m";
    case LengthUnit::centimetres:
      return "cm";
    case LengthUnit::millimetres:
      return "mm";
    case LengthUnit::inches:
      return "in";
    case LengthUnit::cmu:
      return "cmu";
  }
  return "m";
}

std::optional<LengthUnit> unit_from_name(std::string_view name) {
  for (LengthUnit u : {LengthUnit::metres, LengthUnit::centimetres, LengthUnit::millimetres,
                       LengthUnit::inches, LengthUnit::cmu}) {
    if (unit_name(u) == name) return u;
  }
  return std::nullopt;
}

namespace {

bool translation_moves(const BvhDocument& doc, std::size_t joint) {
  const BvhJoint& j = doc.joints[joint];
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    if (j.channels[c] != BvhChannel::x_position && j.channels[c] != BvhChannel::y_position &&
        j.channels[c] != BvhChannel::z_position)
      continue;
    const double first = doc.frame(0)[j.first_channel + c];
    for (std::size_t f = 1; f < doc.frame_count(); ++f) {
      if (std::abs(doc.frame(f)[j.first_channel + c] - first) > 1e-6 * (1.0 + std::abs(first)))
        return true;
    }
  }
  return false;
}

}  // namespace

double skeleton_span(const BvhDocument& doc) {
  const std::size_t n = doc.joints.size();
  std::vector<double> bone(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (doc.joints[i].parent < 0) continue;
    if (doc.frame_count() > 0 && translation_moves(doc, i)) continue;
    bone[i] = doc.frame_count() > 0 ? doc.local_pose(i, doc.frame(0)).position.norm()
                                    : doc.joints[i].offset.norm();
  }
  // Tree diameter by dynamic programming: deepest[i] = longest downward path from i.
  std::vector<double> deepest(n, 0.0);
  double best = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    const BvhJoint& j = doc.joints[k];
    if (j.has_end_site) deepest[k] = std::max(deepest[k], j.end_site.norm());
    best = std::max(best, deepest[k]);
    if (j.parent >= 0) {
      const auto p = static_cast<std::size_t>(j.parent);
      const double via = deepest[k] + bone[k];
      best = std::max(best, deepest[p] + via);
      deepest[p] = std::max(deepest[p], via);
    }
  }
  return best;
}

LengthUnit detect_units(const BvhDocument& doc) {
  const double span = skeleton_span(doc);
  LengthUnit best = LengthUnit::centimetres;
  double best_distance = std::numeric_limits<double>::infinity();
  if (!(span > 0.0)) return best;
  constexpr double kTypicalSpanMetres = 1.8;
  for (LengthUnit u : {LengthUnit::centimetres, LengthUnit::metres, LengthUnit::inches,
                       LengthUnit::millimetres, LengthUnit::cmu}) {
    const double d = std::abs(std::log(span * metres_per_unit(u) / kTypicalSpanMetres));
    if (d < best_distance) {
      best_distance = d;
      best = u;
    }
  }
  return best;
}

}  // namespace sparsebody
