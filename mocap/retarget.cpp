#include "mocap/retarget.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "mocap/naming_schemes.hpp"

namespace sparsebody {
namespace {

using Positions = std::array<Vec3, kJointCount>;
using Known = std::array<bool, kJointCount>;
constexpr std::size_t J(Joint j) {
  return index(j);
}

struct SchemeMatch {
  const NamingScheme* scheme = nullptr;
  std::array<int, kJointCount> source{};
  int matched = 0;
  std::vector<Joint> missing_required;
};

SchemeMatch match_scheme(const NamingScheme& scheme,
                         const std::unordered_map<std::string, int>& by_name) {
  SchemeMatch m;
  m.scheme = &scheme;
  for (std::size_t c = 0; c < kJointCount; ++c) {
    m.source[c] = -1;
    std::string_view alternatives = scheme.source_names[c];
    while (!alternatives.empty() && m.source[c] < 0) {
      const std::size_t bar = alternatives.find('|');
      const auto it = by_name.find(normalised_joint_name(alternatives.substr(0, bar)));
      if (it != by_name.end()) m.source[c] = it->second;
      alternatives =
          bar == std::string_view::npos ? std::string_view{} : alternatives.substr(bar + 1);
    }
    if (m.source[c] >= 0) {
      ++m.matched;
    } else if (joint_is_required(static_cast<Joint>(c))) {
      m.missing_required.push_back(static_cast<Joint>(c));
    }
  }
  return m;
}

std::string describe_unmapped(const BvhDocument& doc, const SchemeMatch& best) {
  std::string msg = doc.source + ": unknown skeleton: cannot map canonical joint";
  msg += best.missing_required.size() > 1 ? "s " : " ";
  for (std::size_t i = 0; i < best.missing_required.size(); ++i) {
    const Joint j = best.missing_required[i];
    msg += (i ? ", " : "") + std::string(kJointNames[J(j)]) + " (" +
           std::string(best.scheme->name) + " expects '" +
           std::string(best.scheme->source_names[J(j)]) + "')";
  }
  msg += "; closest naming scheme: " + std::string(best.scheme->name) + "; source joints:";
  for (const auto& j : doc.joints) msg += " " + j.name;
  msg += ". Rename the joints or add a naming scheme in mocap/naming_schemes.cpp";
  return msg;
}

Result<SchemeMatch> choose_scheme(const BvhDocument& doc, const std::optional<std::string>& want) {
  std::unordered_map<std::string, int> by_name;
  for (std::size_t i = 0; i < doc.joints.size(); ++i)
    by_name.emplace(normalised_joint_name(doc.joints[i].name), static_cast<int>(i));
  std::optional<SchemeMatch> best_complete;
  std::optional<SchemeMatch> best_any;
  bool known = !want.has_value();
  for (const NamingScheme& s : naming_schemes()) {
    if (want && s.name != *want) continue;
    known = true;
    SchemeMatch m = match_scheme(s, by_name);
    if (!best_any || m.matched > best_any->matched) best_any = m;
    if (m.missing_required.empty() && (!best_complete || m.matched > best_complete->matched))
      best_complete = m;
  }
  if (!known) {
    std::string names;
    for (const NamingScheme& s : naming_schemes()) names += " " + std::string(s.name);
    return Error{"unknown naming scheme '" + *want + "'; known schemes:" + names};
  }
  if (!best_complete) return Error{describe_unmapped(doc, *best_any)};
  // Each mapped joint must lie below the source joint of its canonical parent.
  const SchemeMatch& m = *best_complete;
  for (std::size_t c = 1; c < kJointCount; ++c) {
    if (m.source[c] < 0) continue;
    int p = kJointParents[c];
    while (p > 0 && m.source[p] < 0) p = kJointParents[p];
    if (p < 0 || m.source[p] < 0) continue;
    int a = doc.joints[m.source[c]].parent;
    while (a >= 0 && a != m.source[p]) a = doc.joints[a].parent;
    if (a < 0)
      return Error{doc.source + ": joint '" + doc.joints[m.source[c]].name + "' (canonical " +
                   std::string(kJointNames[c]) + ") is not below '" + doc.joints[m.source[p]].name +
                   "' (canonical " + std::string(kJointNames[p]) +
                   ") in the hierarchy; the skeleton does not fit naming scheme " +
                   std::string(m.scheme->name)};
  }
  return m;
}

// Chains along which missing joints are interpolated, lowest joint first.
constexpr std::array<Joint, 6> kTorsoChain = {Joint::pelvis, Joint::spine1, Joint::spine2,
                                              Joint::spine3, Joint::neck,   Joint::head};
constexpr std::array<Joint, 3> kLeftArmChain = {Joint::spine3, Joint::left_collar,
                                                Joint::left_shoulder};
constexpr std::array<Joint, 3> kRightArmChain = {Joint::spine3, Joint::right_collar,
                                                 Joint::right_shoulder};

template <std::size_t N>
void fill_chain(const std::array<Joint, N>& chain, Positions& x, Known& known) {
  std::size_t lower = 0;
  for (std::size_t i = 1; i < N; ++i) {
    if (!known[J(chain[i])]) continue;
    for (std::size_t k = lower + 1; k < i; ++k) {
      const double t = static_cast<double>(k - lower) / static_cast<double>(i - lower);
      x[J(chain[k])] = (1.0 - t) * x[J(chain[lower])] + t * x[J(chain[i])];
      known[J(chain[k])] = true;
    }
    lower = i;
  }
}

void fill_chains(Positions& x, Known& known) {
  fill_chain(kTorsoChain, x, known);
  fill_chain(kLeftArmChain, x, known);
  fill_chain(kRightArmChain, x, known);
}

// The child a joint's bone points at; its world orientation is swung to aim at it.
constexpr int aim_child(std::size_t j) {
  switch (static_cast<Joint>(j)) {
    case Joint::spine1:
      return static_cast<int>(Joint::spine2);
    case Joint::spine2:
      return static_cast<int>(Joint::spine3);
    case Joint::spine3:
      return static_cast<int>(Joint::neck);
    case Joint::neck:
      return static_cast<int>(Joint::head);
    case Joint::left_hip:
      return static_cast<int>(Joint::left_knee);
    case Joint::right_hip:
      return static_cast<int>(Joint::right_knee);
    case Joint::left_knee:
      return static_cast<int>(Joint::left_ankle);
    case Joint::right_knee:
      return static_cast<int>(Joint::right_ankle);
    case Joint::left_ankle:
      return static_cast<int>(Joint::left_foot);
    case Joint::right_ankle:
      return static_cast<int>(Joint::right_foot);
    case Joint::left_collar:
      return static_cast<int>(Joint::left_shoulder);
    case Joint::right_collar:
      return static_cast<int>(Joint::right_shoulder);
    case Joint::left_shoulder:
      return static_cast<int>(Joint::left_elbow);
    case Joint::right_shoulder:
      return static_cast<int>(Joint::right_elbow);
    case Joint::left_elbow:
      return static_cast<int>(Joint::left_wrist);
    case Joint::right_elbow:
      return static_cast<int>(Joint::right_wrist);
    default:
      return -1;
  }
}

enum class Group { legs, torso, arms };
constexpr Group group_of(std::size_t j) {
  switch (static_cast<Joint>(j)) {
    case Joint::pelvis:
    case Joint::left_hip:
    case Joint::right_hip:
    case Joint::left_knee:
    case Joint::right_knee:
    case Joint::left_ankle:
    case Joint::right_ankle:
    case Joint::left_foot:
    case Joint::right_foot:
      return Group::legs;
    case Joint::left_collar:
    case Joint::right_collar:
    case Joint::left_shoulder:
    case Joint::right_shoulder:
    case Joint::left_elbow:
    case Joint::right_elbow:
    case Joint::left_wrist:
    case Joint::right_wrist:
      return Group::arms;
    default:
      return Group::torso;
  }
}

// The two body-geometry directions that define a joint's frame: its bone, and a
// body axis across it (hips' left, shoulders' left, or the chest's forward).
std::pair<Vec3, Vec3> frame_vectors(std::size_t j, const Positions& x, const Known& known) {
  const Vec3 left_hips = x[J(Joint::left_hip)] - x[J(Joint::right_hip)];
  const Vec3 left_shoulders = x[J(Joint::left_shoulder)] - x[J(Joint::right_shoulder)];
  const Vec3 up = x[J(Joint::head)] - x[J(Joint::pelvis)];
  if (j == J(Joint::pelvis)) return {left_hips, x[J(Joint::spine3)] - x[J(Joint::pelvis)]};
  // The head's bone says little about where the face points (skulls are modelled very
  // differently); a headset is level on average, so align it on gravity.
  if (j == J(Joint::head)) return {Vec3::UnitY(), left_shoulders};
  const int c = aim_child(j);
  const Vec3 bone = (c >= 0 && known[c]) ? Vec3(x[c] - x[j]) : Vec3(x[j] - x[kJointParents[j]]);
  switch (group_of(j)) {
    case Group::legs:
      return {bone, left_hips};
    case Group::torso:
      return {bone, left_shoulders};
    case Group::arms:
      return {bone, left_shoulders.cross(up)};
  }
  return {bone, left_hips};
}

// Orthonormal frame [a, b_perp, a x b_perp] and how well-conditioned it is.
std::pair<Mat3, double> frame_from(const Vec3& a, const Vec3& b) {
  const double na = a.norm();
  const double nb = b.norm();
  if (na < 1e-6 || nb < 1e-6) return {Mat3::Identity(), 0.0};
  const Vec3 e0 = a / na;
  const Vec3 bp = b / nb - e0.dot(b / nb) * e0;
  const double w = bp.norm();  // sine of the angle between a and b
  if (w < 1e-3) return {Mat3::Identity(), 0.0};
  Mat3 m;
  m.col(0) = e0;
  m.col(1) = bp / w;
  m.col(2) = e0.cross(m.col(1));
  return {m, w};
}

// Estimated canonical world orientation of joint j from body geometry alone.
std::pair<Quat, double> geometric_orientation(std::size_t j, const Positions& x,
                                              const Positions& rest, const Known& known) {
  const auto [ao, bo] = frame_vectors(j, x, known);
  const auto [ar, br] = frame_vectors(j, rest, known);
  const auto [mo, wo] = frame_from(ao, bo);
  const auto [mr, wr] = frame_from(ar, br);
  return {Quat(mo * mr.transpose()).normalized(), wo * wr};
}

bool looks_like_tpose(const Positions& x) {
  const Vec3 up = (x[J(Joint::head)] - x[J(Joint::pelvis)]).normalized();
  const Vec3 left = (x[J(Joint::left_shoulder)] - x[J(Joint::right_shoulder)]).normalized();
  const double cos_limit = std::cos(25.0 * M_PI / 180.0);
  const auto dir = [&](Joint a, Joint b) { return (x[J(b)] - x[J(a)]).normalized(); };
  return dir(Joint::left_shoulder, Joint::left_wrist).dot(left) > cos_limit &&
         dir(Joint::right_shoulder, Joint::right_wrist).dot(-left) > cos_limit &&
         dir(Joint::left_hip, Joint::left_ankle).dot(-up) > cos_limit &&
         dir(Joint::right_hip, Joint::right_ankle).dot(-up) > cos_limit &&
         std::abs(left.dot(up)) < 0.3;
}

// BVH files store the frame time rounded (0.0333333 for 30 fps); recover the rate the
// exporter meant when the rounding is all that separates it from a whole number.
double snap_frame_rate(double frame_time) {
  const double rate = 1.0 / frame_time;
  const double whole = std::round(rate);
  return std::abs(rate - whole) < 2e-4 * rate ? whole : rate;
}

}  // namespace

Result<std::string> detect_naming_scheme(const BvhDocument& doc) {
  auto m = choose_scheme(doc, std::nullopt);
  if (!m) return m.error();
  return std::string(m.value().scheme->name);
}

constexpr double kMaxEffectorErrorM = 0.01;

Result<RetargetResult> retarget_to_canonical(const BvhDocument& doc,
                                             const RetargetOptions& options) {
  auto chosen = choose_scheme(doc, options.scheme);
  if (!chosen) return chosen.error();
  const SchemeMatch& m = chosen.value();
  const std::size_t frames = doc.frame_count();
  if (frames == 0) return Error{doc.source + ": the file has no frames ('Frames: 0')"};

  RetargetResult result;
  RetargetReport& report = result.report;
  report.scheme = std::string(m.scheme->name);
  report.unit = options.unit.value_or(detect_units(doc));
  const double scale = metres_per_unit(report.unit);

  Known mapped{};
  for (std::size_t c = 0; c < kJointCount; ++c) {
    mapped[c] = m.source[c] >= 0;
    if (!mapped[c]) report.filled.push_back(static_cast<Joint>(c));
  }

  // Source world poses of the mapped joints, in metres.
  std::vector<Positions> x(frames);
  std::vector<std::array<Quat, kJointCount>> source_rot(frames);
  std::vector<Pose> world;
  Known known = mapped;
  for (std::size_t f = 0; f < frames; ++f) {
    doc.world_poses(doc.frame(f), world);
    for (std::size_t c = 0; c < kJointCount; ++c) {
      if (!mapped[c]) continue;
      x[f][c] = world[m.source[c]].position * scale;
      source_rot[f][c] = world[m.source[c]].orientation;
    }
    known = mapped;
    fill_chains(x[f], known);
  }

  // Rest pose: frame 0 with every rotation channel zeroed.
  std::vector<double> rest_frame(doc.frame(0).begin(), doc.frame(0).end());
  for (const auto& j : doc.joints)
    for (std::size_t c = 0; c < j.channels.size(); ++c)
      if (j.channels[c] == BvhChannel::x_rotation || j.channels[c] == BvhChannel::y_rotation ||
          j.channels[c] == BvhChannel::z_rotation)
        rest_frame[j.first_channel + c] = 0.0;
  doc.world_poses(rest_frame, world);
  Positions x_rest;
  std::array<Quat, kJointCount> rot_rest;
  for (std::size_t c = 0; c < kJointCount; ++c) {
    if (!mapped[c]) continue;
    x_rest[c] = world[m.source[c]].position * scale;
    rot_rest[c] = world[m.source[c]].orientation;
  }
  Known rest_known = mapped;
  fill_chains(x_rest, rest_known);

  report.alignment = m.scheme->canonical_frames ? RestAlignment::canonical
                     : looks_like_tpose(x_rest) ? RestAlignment::tpose
                                                : RestAlignment::from_motion;

  // Per-joint constant: canonical world orientation = source world orientation * align.
  const Positions standard_rest = Skeleton::standard().rest_positions();
  std::array<Quat, kJointCount> align;
  align.fill(Quat::Identity());
  for (std::size_t c = 0; c < kJointCount; ++c) {
    if (!mapped[c] || report.alignment == RestAlignment::canonical) continue;
    if (report.alignment == RestAlignment::tpose) {
      align[c] =
          rot_rest[c].conjugate() * geometric_orientation(c, x_rest, standard_rest, known).first;
      continue;
    }
    QuatAverager avg;
    for (std::size_t f = 0; f < frames; ++f) {
      const auto [q, w] = geometric_orientation(c, x[f], standard_rest, known);
      if (w > 0.0) avg.add(source_rot[f][c].conjugate() * q, w);
    }
    align[c] = avg.mean();
  }

  std::vector<std::array<Quat, kJointCount>> canon_rot(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t c = 0; c < kJointCount; ++c) {
      canon_rot[f][c] = mapped[c] ? Quat((source_rot[f][c] * align[c]).normalized())
                                  : canon_rot[f][kJointParents[c]];
    }
  }

  // Missing feet: where the standard skeleton's foot is, scaled to the subject's shin.
  const Skeleton standard = Skeleton::standard();
  for (Joint foot : {Joint::left_foot, Joint::right_foot}) {
    if (mapped[J(foot)]) continue;
    const std::size_t ankle = kJointParents[J(foot)];
    const std::size_t knee = kJointParents[ankle];
    double shin = 0.0;
    for (std::size_t f = 0; f < frames; ++f) shin += (x[f][ankle] - x[f][knee]).norm();
    shin /= static_cast<double>(frames);
    const Vec3 offset = standard.offsets[J(foot)] * (shin / standard.offsets[ankle].norm());
    for (std::size_t f = 0; f < frames; ++f)
      x[f][J(foot)] = x[f][ankle] + canon_rot[f][ankle] * offset;
  }

  // Bone offsets: the time-average of each child's position in its parent's frame.
  Skeleton& skeleton = result.motion.skeleton;
  skeleton.offsets[0] = Vec3::Zero();
  for (std::size_t c = 1; c < kJointCount; ++c) {
    const std::size_t p = kJointParents[c];
    Vec3 sum = Vec3::Zero();
    for (std::size_t f = 0; f < frames; ++f)
      sum += canon_rot[f][p].conjugate() * (x[f][c] - x[f][p]);
    skeleton.offsets[c] = sum / static_cast<double>(frames);
  }

  // Local rotations, each bone swung (minimally) to aim at its source child so that
  // errors of non-rigid source chains do not accumulate down to the head and wrists.
  result.motion.frame_rate = snap_frame_rate(doc.frame_time);
  result.motion.frames.resize(frames);
  constexpr std::array<Joint, 3> kEffectors = {Joint::head, Joint::left_wrist, Joint::right_wrist};
  for (std::size_t f = 0; f < frames; ++f) {
    MotionFrame& out = result.motion.frames[f];
    out.root_position = x[f][0];
    Positions fk;
    std::array<Quat, kJointCount> w;
    for (std::size_t c = 0; c < kJointCount; ++c) {
      const int p = kJointParents[c];
      fk[c] = p < 0 ? x[f][0] : Vec3(fk[p] + w[p] * skeleton.offsets[c]);
      w[c] = canon_rot[f][c];
      const int a = aim_child(c);
      if (a >= 0) {
        const Vec3 have = w[c] * skeleton.offsets[a];
        const Vec3 want = x[f][a] - fk[c];
        if (have.norm() > 1e-5 && want.norm() > 1e-5)
          w[c] = (rotation_between(have.normalized(), want.normalized()) * w[c]).normalized();
      }
      out.local_rotations[c] = p < 0 ? w[c] : Quat((w[p].conjugate() * w[c]).normalized());
    }
    for (Joint e : kEffectors)
      report.max_effector_error_m =
          std::max(report.max_effector_error_m, (fk[J(e)] - x[f][J(e)]).norm());
  }
  // A take that maps at all maps to within micrometres (float rounding); beyond a
  // centimetre the motion would be garbage written with exit status 0.
  if (!(report.max_effector_error_m <= kMaxEffectorErrorM))
    return Error{doc.source + ": retargeted, the head or a wrist lands " +
                 std::to_string(report.max_effector_error_m) +
                 " m from where the file puts it (at most 0.01 m is a faithful mapping): its skeleton or "
                 "motion is not a body this can map; check the file, or give --scheme and --units"};
  return result;
}

}  // namespace sparsebody
