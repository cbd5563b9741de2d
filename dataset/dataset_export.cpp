#include "dataset/dataset_export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/forward_kinematics.hpp"
#include "core/rotation.hpp"
#include "core/safetensors.hpp"
#include "core/random.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "mocap/motion_loader.hpp"
#include "mocap/resample.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody {
namespace {

std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The same take turned about the vertical axis through the origin.
Motion turned(const Motion& m, double yaw) {
  Motion out = m;
  const Quat r = axis_angle(Vec3::UnitY(), yaw);
  for (auto& f : out.frames) {
    f.root_position = r * f.root_position;
    f.local_rotations[0] = (r * f.local_rotations[0]).normalized();
  }
  return out;
}

}  // namespace

Result<std::vector<std::string>> find_bvh_files(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> files;
  if (fs::is_regular_file(path, ec)) return std::vector<std::string>{path};
  if (!fs::is_directory(path, ec)) return Error{path + ": no such file or folder"};
  for (auto it = fs::recursive_directory_iterator(path, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".bvh") files.push_back(it->path().string());
  }
  if (ec) return Error{path + ": cannot list: " + ec.message()};
  if (files.empty()) return Error{path + ": no .bvh files found"};
  std::sort(files.begin(), files.end());
  return files;
}

bool is_validation_take(const std::string& stem, double validation_fraction) {
  return static_cast<double>(fnv1a(stem) % 10000) < validation_fraction * 10000.0;
}

Result<DatasetSummary> export_dataset(const std::vector<std::string>& bvh_files,
                                      const std::string& out_path, const DatasetOptions& options) {
  DatasetSummary summary;
  std::vector<float> features, rot6d, joints, head, skeletons;
  std::vector<std::int32_t> frame_clip, valid, clip_start, clip_length, clip_split, clip_take;
  nlohmann::json clips = nlohmann::json::array();
  std::uint64_t source_hash = 1469598103934665603ULL;
  TrackerOptions tracker_options;
  tracker_options.rate_hz = options.rate_hz;
  tracker_options.velocity = options.velocity;
  Random yaw_rng(options.seed);

  for (std::size_t take = 0; take < bvh_files.size(); ++take) {
    const std::string& file = bvh_files[take];
    const std::string stem = std::filesystem::path(file).stem().string();
    auto loaded = load_canonical_motion(file);
    if (!loaded) {
      summary.skipped.push_back(loaded.error().message);
      continue;
    }
    const Motion& motion = loaded.value().motion;
    source_hash = fnv1a(stem, source_hash);
    source_hash = fnv1a(std::to_string(motion.frames.size()), source_hash);
    const bool validation = is_validation_take(stem, options.validation_fraction);
    std::size_t take_frames = 0;
    for (int a = 0; a < options.augmentations; ++a) {
      const double yaw = options.random_yaw ? yaw_rng.uniform() * 2.0 * std::numbers::pi : 0.0;
      const Motion m = turned(motion, yaw);
      SimulatorSettings sim = default_simulator_settings();
      sim.seed = options.seed * 1000003ULL + take * 131ULL + static_cast<std::uint64_t>(a);
      auto source = create_simulated_source(m, sim, Playback{}, stem);
      auto tracker = BodyTracker::create(nullptr, tracker_options);
      if (!tracker) return tracker.error();
      const auto clip = static_cast<std::int32_t>(clip_start.size());
      const std::size_t clip_first = frame_clip.size();
      const auto replayed = replay_offline(tracker.value(), *source, [&](const TrackerTick& tick) {
        const AlignedFrame& f = tick.devices;
        const MotionPose truth_pose = motion_pose_at(m, f.t_ns);
        const MotionFrame& truth = truth_pose.frame;
        const JointPoses& truth_world = truth_pose.world;
        features.insert(features.end(), tick.features.begin(), tick.features.end());
        for (std::size_t j = 0; j < kJointCount; ++j) {
          const Rot6d r = rot6d_from_quat(truth.local_rotations[j]);
          for (double v : r) rot6d.push_back(static_cast<float>(v));
          for (int k = 0; k < 3; ++k)
            joints.push_back(static_cast<float>(truth_world[j].position[k]));
        }
        for (int k = 0; k < 3; ++k)
          head.push_back(static_cast<float>(f.poses[index(DeviceRole::head)].position[k]));
        frame_clip.push_back(clip);
        valid.push_back(f.valid() ? 1 : 0);
      });
      if (!replayed) return replayed.error();
      const std::size_t clip_frames = frame_clip.size() - clip_first;
      if (clip_frames == 0) continue;
      clip_start.push_back(static_cast<std::int32_t>(clip_first));
      clip_length.push_back(static_cast<std::int32_t>(clip_frames));
      clip_split.push_back(validation ? 1 : 0);
      clip_take.push_back(static_cast<std::int32_t>(take));
      for (const Vec3& o : m.skeleton.offsets)
        for (int k = 0; k < 3; ++k) skeletons.push_back(static_cast<float>(o[k]));
      clips.push_back({{"name", stem},
                       {"augmentation", a},
                       {"yaw", yaw},
                       {"split", validation ? "validation" : "train"},
                       {"frames", clip_frames}});
      take_frames += clip_frames;
    }
    if (take_frames == 0) {
      summary.skipped.push_back(file + ": too short to give a single tick");
      continue;
    }
    ++summary.takes;
    ++(validation ? summary.validation_takes : summary.train_takes);
    summary.frames += take_frames;
  }
  if (summary.frames == 0)
    return Error{"no usable take among " + std::to_string(bvh_files.size()) + " files"};

  const auto n = static_cast<std::int64_t>(frame_clip.size());
  const auto c = static_cast<std::int64_t>(clip_start.size());
  const auto features_per_tick = static_cast<std::int64_t>(kFeatureCount);
  const auto joints_per_tick = static_cast<std::int64_t>(kJointCount);
  const auto rot6d_values = static_cast<std::int64_t>(kRot6dValues);
  SafetensorsWriter w;
  w.add("features", {n, features_per_tick}, features);
  w.add("rot6d", {n, joints_per_tick, rot6d_values}, rot6d);
  w.add("joints", {n, joints_per_tick, 3}, joints);
  w.add("head_device", {n, 3}, head);
  w.add("frame_clip", {n}, frame_clip);
  w.add("valid", {n}, valid);
  w.add("clip_start", {c}, clip_start);
  w.add("clip_length", {c}, clip_length);
  w.add("clip_split", {c}, clip_split);
  w.add("clip_skeleton", {c, joints_per_tick, 3}, skeletons);
  w.set_metadata("format", "sparsebody-dataset");
  w.set_metadata("format_version", "1");
  w.set_metadata("feature_version", std::to_string(kFeatureVersion));
  w.set_metadata("velocity_source", std::string(to_string(options.velocity)));
  w.set_metadata("rate_hz", std::to_string(options.rate_hz));
  w.set_metadata("augmentations", std::to_string(options.augmentations));
  w.set_metadata("validation_fraction", std::to_string(options.validation_fraction));
  w.set_metadata("seed", std::to_string(options.seed));
  w.set_metadata("random_yaw", options.random_yaw ? "true" : "false");
  w.set_metadata("source_hash", hex(source_hash));
  w.set_metadata("clips", clips.dump());
  const Status st = w.write(out_path);
  if (!st) return st.error();
  return summary;
}

}  // namespace sparsebody
