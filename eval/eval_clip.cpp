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
  const auto need = [&](const char* name) { return f.find(name); };
  const TensorView *feats = need("features"), *rot = need("rot6d"), *joints = need("joints"),
                   *head = need("head_device"), *start = need("clip_start"),
                   *len = need("clip_length"), *split = need("clip_split"),
                   *skel = need("clip_skeleton");
  if (!feats || !rot || !joints || !head || !start || !len || !split || !skel)
    return Error{path + ": a dataset tensor is missing; re-export it"};
  const nlohmann::json names = nlohmann::json::parse(f.metadata().at("clips"), nullptr, false);
  VelocitySource velocity = VelocitySource::world;
  if (const auto v = f.metadata().find("velocity_source"); v != f.metadata().end()) {
    const auto parsed = parse_velocity_source(v->second);
    if (!parsed) return Error{path + ": metadata velocity_source '" + v->second + "' is unknown"};
    velocity = *parsed;
  }
  const auto n_frames = static_cast<std::size_t>(feats->shape[0]);
  std::vector<EvalClip> out;
  for (std::int64_t c = 0; c < start->shape[0]; ++c) {
    if (!all && split->as_i32()[static_cast<std::size_t>(c)] != 1) continue;
    EvalClip clip;
    clip.velocity_source = velocity;
    clip.name = names.is_array() && c < static_cast<std::int64_t>(names.size())
                    ? names[static_cast<std::size_t>(c)].value("name", "clip")
                    : "clip" + std::to_string(c);
    clip.motion = motion_label(clip.name);
    for (std::size_t j = 0; j < kJointCount; ++j)
      for (int k = 0; k < 3; ++k)
        clip.skeleton.offsets[j][k] =
            static_cast<double>(skel->as_f32()[(static_cast<std::size_t>(c) * kJointCount + j) * 3 +
                                               static_cast<std::size_t>(k)]);
    const auto s0 = static_cast<std::size_t>(start->as_i32()[static_cast<std::size_t>(c)]);
    const auto n = static_cast<std::size_t>(len->as_i32()[static_cast<std::size_t>(c)]);
    if (s0 + n > n_frames)
      return Error{path + ": clip " + std::to_string(c) + " runs past the data"};
    for (std::size_t t = s0; t < s0 + n; ++t) {
      FeatureFrame x;
      for (std::size_t k = 0; k < kFeatureCount; ++k) x[k] = feats->as_f32()[t * kFeatureCount + k];
      clip.features.push_back(x);
      const auto h = head->as_f32();
      clip.head_device.emplace_back(h[3 * t], h[3 * t + 1], h[3 * t + 2]);
      std::array<Quat, kJointCount> r;
      JointPoses w;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        Rot6d v;
        for (std::size_t k = 0; k < 6; ++k)
          v[k] = static_cast<double>(rot->as_f32()[(t * kJointCount + j) * 6 + k]);
        r[j] = quat_from_rot6d(v);
        const auto p = joints->as_f32();
        w[j].position = Vec3(p[(t * kJointCount + j) * 3], p[(t * kJointCount + j) * 3 + 1],
                             p[(t * kJointCount + j) * 3 + 2]);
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
