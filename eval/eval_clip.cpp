#include "eval/eval_clip.hpp"

#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/rotation.hpp"
#include "core/safetensors.hpp"
#include "mocap/motion_loader.hpp"

namespace sparsebody {

std::string motion_label(const std::string& stem) {
  if (stem.rfind("dataset-", 0) == 0) {
    const auto a = stem.find('_');
    const auto b = stem.find('_', a + 1);
    if (a != std::string::npos && b != std::string::npos) return stem.substr(a + 1, b - a - 1);
  }
  std::string s = stem;
  const auto u = s.rfind('_');
  if (u != std::string::npos && u + 1 < s.size() &&
      std::all_of(s.begin() + static_cast<long>(u) + 1, s.end(),
                  [](unsigned char c) { return std::isdigit(c); }))
    s.resize(u);
  return s;
}

Result<std::vector<EvalClip>> clips_from_dataset(const std::string& path, bool all) {
  auto file = SafetensorsFile::read(path);
  if (!file) return file.error();
  const SafetensorsFile& f = file.value();
  const auto meta = f.metadata().find("format");
  if (meta == f.metadata().end() || meta->second != "sparsebody-dataset")
    return Error{path + ": not a dataset written by 'sparsebody dataset'"};
  // Every tensor's dtype and shape is checked against what reads it: the frame count from
  // "features", the clip count from "clip_start", the rest must agree with them.
  const TensorView* feats_view = f.find("features");
  const TensorView* start_view = f.find("clip_start");
  if (!feats_view || feats_view->shape.size() != 2 || !start_view || start_view->shape.size() != 1)
    return Error{path + ": the tensors 'features' [frames, 54] and 'clip_start' [clips] are "
                 "missing or misshapen; re-export the dataset"};
  const std::int64_t frames = feats_view->shape[0], clips = start_view->shape[0];
  const auto J = static_cast<std::int64_t>(kJointCount);
  auto feats = f.f32("features", {frames, static_cast<std::int64_t>(kFeatureCount)});
  auto rot = f.f32("rot6d", {frames, J, 6});
  auto joints = f.f32("joints", {frames, J, 3});
  auto head = f.f32("head_device", {frames, 3});
  auto start = f.i32("clip_start", {clips});
  auto len = f.i32("clip_length", {clips});
  auto split = f.i32("clip_split", {clips});
  auto skel = f.f32("clip_skeleton", {clips, J, 3});
  for (const Error* e : {feats.ok() ? nullptr : &feats.error(), rot.ok() ? nullptr : &rot.error(),
                         joints.ok() ? nullptr : &joints.error(), head.ok() ? nullptr : &head.error(),
                         start.ok() ? nullptr : &start.error(), len.ok() ? nullptr : &len.error(),
                         split.ok() ? nullptr : &split.error(), skel.ok() ? nullptr : &skel.error()})
    if (e) return Error{e->message + "; re-export the dataset"};
  nlohmann::json names;
  if (const auto c = f.metadata().find("clips"); c != f.metadata().end())
    names = nlohmann::json::parse(c->second, nullptr, false);
  VelocitySource velocity = VelocitySource::world;
  if (const auto v = f.metadata().find("velocity_source"); v != f.metadata().end()) {
    const auto parsed = parse_velocity_source(v->second);
    if (!parsed) return Error{path + ": metadata velocity_source '" + v->second + "' is unknown"};
    velocity = *parsed;
  }
  const auto n_frames = static_cast<std::size_t>(frames);
  std::vector<EvalClip> out;
  for (std::size_t c = 0; c < static_cast<std::size_t>(clips); ++c) {
    if (!all && split.value()[c] != 1) continue;
    EvalClip clip;
    clip.velocity_source = velocity;
    clip.name = "clip" + std::to_string(c);
    if (names.is_array() && c < names.size() && names[c].is_object() && names[c].contains("name") &&
        names[c]["name"].is_string())
      clip.name = names[c]["name"].get<std::string>();
    clip.motion = motion_label(clip.name);
    for (std::size_t j = 0; j < kJointCount; ++j)
      for (std::size_t k = 0; k < 3; ++k)
        clip.skeleton.offsets[j][static_cast<Eigen::Index>(k)] =
            static_cast<double>(skel.value()[(c * kJointCount + j) * 3 + k]);
    const std::int32_t first = start.value()[c], count = len.value()[c];
    if (first < 0 || count < 0 || static_cast<std::size_t>(first) + static_cast<std::size_t>(count) > n_frames)
      return Error{path + ": clip " + std::to_string(c) + " (frames " + std::to_string(first) + " + " +
                   std::to_string(count) + ") is not within the " + std::to_string(n_frames) +
                   " frames; re-export the dataset"};
    const auto s0 = static_cast<std::size_t>(first);
    const auto n = static_cast<std::size_t>(count);
    const auto x = feats.value(), h = head.value(), r6 = rot.value(), p = joints.value();
    for (std::size_t t = s0; t < s0 + n; ++t) {
      FeatureFrame frame;
      for (std::size_t k = 0; k < kFeatureCount; ++k) frame[k] = x[t * kFeatureCount + k];
      clip.features.push_back(frame);
      clip.head_device.emplace_back(static_cast<double>(h[3 * t]), static_cast<double>(h[3 * t + 1]),
                                    static_cast<double>(h[3 * t + 2]));
      std::array<Quat, kJointCount> r;
      JointPoses w;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        Rot6d v;
        for (std::size_t k = 0; k < 6; ++k) v[k] = static_cast<double>(r6[(t * kJointCount + j) * 6 + k]);
        r[j] = quat_from_rot6d(v);
        const std::size_t at = (t * kJointCount + j) * 3;
        w[j].position = Vec3(static_cast<double>(p[at]), static_cast<double>(p[at + 1]),
                             static_cast<double>(p[at + 2]));
      }
      clip.truth_rotations.push_back(r);
      clip.truth_world.push_back(w);
    }
    out.push_back(std::move(clip));
  }
  if (out.empty()) return Error{path + ": no " + std::string(all ? "" : "validation ") + "clips"};
  return out;
}

Result<std::vector<EvalTake>> takes_from_bvh(const std::vector<std::string>& files,
                                             std::uint64_t seed,
                                             std::vector<std::string>& skipped) {
  std::vector<EvalTake> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    auto loaded = load_canonical_motion(files[i]);
    if (!loaded) {
      skipped.push_back(loaded.error().message);
      continue;
    }
    EvalTake take;
    take.name = std::filesystem::path(files[i]).stem().string();
    take.motion = motion_label(take.name);
    take.truth = std::move(loaded.value().motion);
    take.devices = default_simulator_settings();
    take.devices.seed = seed * 7919ULL + i;
    out.push_back(std::move(take));
  }
  if (out.empty()) return Error{"no usable take among " + std::to_string(files.size()) + " files"};
  return out;
}

}  // namespace sparsebody
