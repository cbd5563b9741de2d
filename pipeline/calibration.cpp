#include "pipeline/calibration.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/text_file.hpp"

#include "core/device_mounting.hpp"

namespace sparsebody {
namespace {

constexpr int kFileVersion = 1;
constexpr double kMinHeadset = 0.8;
constexpr double kMaxHeadset = 2.6;

double percentile(const std::array<std::uint32_t, 3000>& h, std::uint64_t count, double q) {
  const auto target = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    seen += h[i];
    if (seen >= target && seen > 0) return (static_cast<double>(i) + 0.5) * 1e-3;
  }
  return 0.0;
}

void add_to(std::array<std::uint32_t, 3000>& h, double metres) {
  const auto bin = static_cast<long>(std::floor(metres * 1e3));
  if (bin >= 0 && bin < static_cast<long>(h.size())) ++h[static_cast<std::size_t>(bin)];
}

}  // namespace

double tpose_controller_span(const Skeleton& skeleton) {
  const auto rest = skeleton.rest_positions();
  const Vec3 l =
      rest[index(Joint::left_wrist)] + default_device_offset(DeviceRole::left_hand).position;
  const Vec3 r =
      rest[index(Joint::right_wrist)] + default_device_offset(DeviceRole::right_hand).position;
  return (l - r).norm();
}

Skeleton skeleton_for(double headset_height_m, double controller_span_m) {
  const double head_joint = headset_height_m - default_device_offset(DeviceRole::head).position.y();
  Skeleton s = Skeleton::standard().scaled_to_head_height(head_joint - kFootJointHeight);
  if (controller_span_m <= 0.0) return s;
  // Scale upper and lower arms (not the collars) to the measured span. In the T-pose
  // the arms lie along X, so the span grows linearly with their length.
  const double now = tpose_controller_span(s);
  const auto rest = s.rest_positions();
  const double arms = (rest[index(Joint::left_wrist)] - rest[index(Joint::left_shoulder)]).norm() +
                      (rest[index(Joint::right_wrist)] - rest[index(Joint::right_shoulder)]).norm();
  const double k = std::clamp(1.0 + (controller_span_m - now) / arms, 0.6, 1.6);
  for (Joint j : {Joint::left_elbow, Joint::right_elbow, Joint::left_wrist, Joint::right_wrist})
    s.offsets[index(j)] *= k;
  return s;
}

void CalibrationEstimator::add(const AlignedFrame& frame) {
  ++frames_;
  if (!frame.device_valid(DeviceRole::head)) return;
  const double head_y = frame.poses[index(DeviceRole::head)].position.y();
  add_to(height_, head_y);
  ++height_count_;
  if (!frame.device_valid(DeviceRole::left_hand) || !frame.device_valid(DeviceRole::right_hand))
    return;
  // A T-pose: both controllers level with each other, near shoulder height (a fifth of
  // the headset height below it), far apart horizontally.
  const Vec3& l = frame.poses[index(DeviceRole::left_hand)].position;
  const Vec3& r = frame.poses[index(DeviceRole::right_hand)].position;
  const double shoulder_y = 0.82 * head_y;
  const double horizontal = std::hypot(l.x() - r.x(), l.z() - r.z());
  if (std::abs(l.y() - r.y()) < 0.08 && std::abs(l.y() - shoulder_y) < 0.15 &&
      std::abs(r.y() - shoulder_y) < 0.15 && horizontal > 0.75 * head_y) {
    add_to(span_, (l - r).norm());
    ++span_count_;
  }
}

Result<Calibration> CalibrationEstimator::result() const {
  constexpr std::uint64_t kMinFrames = 30;
  if (height_count_ < kMinFrames)
    return Error{"calibration needs at least " + std::to_string(kMinFrames) +
                 " ticks with the headset tracked; got " + std::to_string(height_count_) +
                 ". Record longer, standing upright for part of it"};
  Calibration c;
  // Standing height: a high percentile, robust to crouching and to the odd tall sample.
  c.headset_height_m = percentile(height_, height_count_, 0.9);
  if (c.headset_height_m < kMinHeadset || c.headset_height_m > kMaxHeadset)
    return Error{"measured standing headset height " + std::to_string(c.headset_height_m) +
                 " m is outside " + std::to_string(kMinHeadset) + "-" +
                 std::to_string(kMaxHeadset) + " m: is the floor at y = 0 in the device log?"};
  c.span_measured = span_count_ >= 10;
  c.tpose_ticks = span_count_;
  c.skeleton = skeleton_for(c.headset_height_m, 0.0);
  if (c.span_measured) {
    c.controller_span_m = percentile(span_, span_count_, 0.95);
    c.skeleton = skeleton_for(c.headset_height_m, c.controller_span_m);
  } else {
    c.controller_span_m = tpose_controller_span(c.skeleton);
  }
  return c;
}

Status save_calibration(const std::string& path, const Calibration& c) {
  toml::table t;
  t.insert("version", kFileVersion);
  t.insert("headset_height_m", c.headset_height_m);
  t.insert("controller_span_m", c.controller_span_m);
  t.insert("span_measured", c.span_measured);
  toml::table offsets;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vec3& o = c.skeleton.offsets[j];
    offsets.insert(std::string(kJointNames[j]), toml::array{o.x(), o.y(), o.z()});
  }
  t.insert("skeleton_offsets_m", std::move(offsets));
  std::ostringstream text;
  text << "# sparsebody calibration: standing headset height, T-pose controller span and\n"
          "# the skeleton scaled from them (joint offsets from their parents, metres).\n"
       << t << "\n";
  return replace_text_file(path, text.str());
}

Result<Calibration> load_calibration(const std::string& path) {
  // Debian's toml++ is built with exceptions, so parse errors arrive as one; this is
  // the only place it is caught, and it becomes an Error naming file and line.
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << path;
    if (e.source().begin.line > 0) where << ":" << e.source().begin.line;
    return Error{where.str() + ": " + std::string(e.description())};
  }
  const auto key_error = [&](const std::string& key, const std::string& what) {
    return Error{path + ": key '" + key + "': " + what};
  };
  const auto version = t["version"].value<int64_t>();
  if (!version || *version != kFileVersion)
    return key_error("version", "expected " + std::to_string(kFileVersion) +
                                    "; recalibrate with 'sparsebody calibrate'");
  Calibration c;
  const auto h = t["headset_height_m"].value<double>();
  if (!h || !std::isfinite(*h) || *h < kMinHeadset || *h > kMaxHeadset)
    return key_error("headset_height_m", "missing or outside 0.8-2.6 m");
  c.headset_height_m = *h;
  const auto span = t["controller_span_m"].value<double>();
  if (!span || !std::isfinite(*span) || *span < 0.3 || *span > 3.5)
    return key_error("controller_span_m", "missing or outside 0.3-3.5 m");
  c.controller_span_m = *span;
  c.span_measured = t["span_measured"].value_or(false);
  const toml::table* offsets = t["skeleton_offsets_m"].as_table();
  if (!offsets) return key_error("skeleton_offsets_m", "missing table");
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::string name(kJointNames[j]);
    const toml::array* a = (*offsets)[name].as_array();
    if (!a || a->size() != 3) return key_error("skeleton_offsets_m." + name, "expected [x, y, z]");
    for (std::size_t k = 0; k < 3; ++k) {
      const auto v = (*a)[k].value<double>();
      if (!v || !std::isfinite(*v) || std::abs(*v) > 2.0)
        return key_error("skeleton_offsets_m." + name, "values must be finite metres under 2 m");
      c.skeleton.offsets[j][static_cast<Eigen::Index>(k)] = *v;
    }
  }
  return c;
}

}  // namespace sparsebody
