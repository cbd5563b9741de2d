#include "mocap/bvh_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/text_file.hpp"

namespace sparsebody {

namespace {

constexpr double kPi = std::numbers::pi;

double wrap_near(double angle, double reference) {
  return angle - 2.0 * kPi * std::round((angle - reference) / (2.0 * kPi));
}

double distance(const Vec3& a, const Vec3& b) {
  return std::abs(a.x() - b.x()) + std::abs(a.y() - b.y()) + std::abs(a.z() - b.z());
}

bool is_leaf(std::size_t j) {
  for (std::size_t c = 0; c < kJointCount; ++c)
    if (kJointParents[c] == static_cast<int>(j)) return false;
  return true;
}

// Where a leaf's End Site goes: along its bone, a plausible length for the body part.
Vec3 end_site(const Skeleton& skeleton, std::size_t j) {
  const Vec3 bone = skeleton.offsets[j];
  const double scale = skeleton.head_height() / Skeleton::standard().head_height();
  if (j == index(Joint::head)) return Vec3(0.0, 0.12, 0.02) * scale;
  const double length = j == index(Joint::left_foot) || j == index(Joint::right_foot) ? 0.05 : 0.08;
  return bone.norm() > 1e-9 ? Vec3(bone.normalized() * length * scale) : Vec3::Zero();
}

void write_joint(fmt::memory_buffer& b, const Skeleton& s, std::size_t j, int depth, double k) {
  const std::string indent(static_cast<std::size_t>(depth), '\t');
  const Vec3 o = s.offsets[j] * k;
  if (j == 0) {
    fmt::format_to(std::back_inserter(b), "ROOT {}\n{{\n", kJointNames[j]);
    fmt::format_to(std::back_inserter(b), "\tOFFSET 0 0 0\n");
    fmt::format_to(std::back_inserter(b),
                   "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
  } else {
    fmt::format_to(std::back_inserter(b), "{}JOINT {}\n{}{{\n", indent, kJointNames[j], indent);
    fmt::format_to(std::back_inserter(b), "{}\tOFFSET {:.6f} {:.6f} {:.6f}\n", indent, o.x(), o.y(),
                   o.z());
    fmt::format_to(std::back_inserter(b), "{}\tCHANNELS 3 Zrotation Xrotation Yrotation\n", indent);
  }
  if (is_leaf(j)) {
    const Vec3 e = end_site(s, j) * k;
    fmt::format_to(std::back_inserter(b),
                   "{0}\tEnd Site\n{0}\t{{\n{0}\t\tOFFSET {1:.6f} {2:.6f} {3:.6f}\n{0}\t}}\n",
                   indent, e.x(), e.y(), e.z());
  }
  for (std::size_t c = 0; c < kJointCount; ++c)
    if (kJointParents[c] == static_cast<int>(j)) write_joint(b, s, c, depth + 1, k);
  fmt::format_to(std::back_inserter(b), "{}}}\n", indent);
}

}  // namespace

Vec3 euler_zxy(const Quat& q, const Vec3& previous) {
  const Mat3 r = q.normalized().toRotationMatrix();
  const double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  double z = 0.0;
  double y = 0.0;
  if (std::abs(std::cos(x)) > 1e-9) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {  // gimbal lock: only z + y (or z - y) is defined; keep y where it was
    y = previous.y();
    z = std::atan2(r(1, 0), r(0, 0)) - (x > 0 ? y : -y);
  }
  // The same rotation is also (z + pi, pi - x, y + pi); take whichever is nearer.
  Vec3 a(wrap_near(x, previous.x()), wrap_near(y, previous.y()), wrap_near(z, previous.z()));
  Vec3 b(wrap_near(kPi - x, previous.x()), wrap_near(y + kPi, previous.y()),
         wrap_near(z + kPi, previous.z()));
  return distance(a, previous) <= distance(b, previous) ? a : b;
}

std::string format_bvh_hierarchy(const Skeleton& skeleton, LengthUnit unit) {
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "HIERARCHY\n");
  write_joint(b, skeleton, 0, 0, 1.0 / metres_per_unit(unit));
  return fmt::to_string(b);
}

BvhFrameFormatter::BvhFrameFormatter(LengthUnit unit) : scale_(1.0 / metres_per_unit(unit)) {
  // Channels are written in hierarchy (depth-first) order, which differs from SMPL order.
  std::size_t n = 0;
  const auto visit = [&](auto&& self, std::size_t j) -> void {
    order_[n++] = j;
    for (std::size_t c = 0; c < kJointCount; ++c)
      if (kJointParents[c] == static_cast<int>(j)) self(self, c);
  };
  visit(visit, 0);
  previous_.fill(Vec3::Zero());
}

void BvhFrameFormatter::append(const MotionFrame& f, std::string& out) {
  constexpr double kDeg = 180.0 / kPi;
  const Vec3 p = f.root_position * scale_;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "{:.6f} {:.6f} {:.6f}", p.x(), p.y(), p.z());
  for (std::size_t j : order_) {
    previous_[j] = euler_zxy(f.local_rotations[j], previous_[j]);
    const Vec3& e = previous_[j];
    fmt::format_to(it, " {:.6f} {:.6f} {:.6f}", e.z() * kDeg, e.x() * kDeg, e.y() * kDeg);
  }
  out.push_back('\n');
}

std::string format_bvh(const Motion& motion, LengthUnit unit) {
  std::string out = format_bvh_hierarchy(motion.skeleton, unit);
  fmt::format_to(std::back_inserter(out), "MOTION\nFrames: {}\nFrame Time: {:.9f}\n",
                 motion.frames.size(), 1.0 / motion.frame_rate);
  BvhFrameFormatter frames(unit);
  for (const MotionFrame& f : motion.frames) frames.append(f, out);
  return out;
}

Status write_bvh_file(const std::string& path, const Motion& motion, LengthUnit unit) {
  return write_text_file(path, format_bvh(motion, unit));
}

}  // namespace sparsebody
