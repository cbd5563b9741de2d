// A parsed BVH file: the joint hierarchy exactly as written, and the motion values.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/pose.hpp"

namespace sparsebody {

enum class BvhChannel { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhDocument::joints; parents precede children
  Vec3 offset = Vec3::Zero();
  std::vector<BvhChannel> channels;
  std::size_t first_channel = 0;  // column of channels[0] in a frame line
  bool has_end_site = false;
  Vec3 end_site = Vec3::Zero();
  int line = 0;  // line of the JOINT/ROOT keyword, for error messages
};

struct BvhDocument {
  std::string source;  // file name, for messages
  std::vector<BvhJoint> joints;
  std::size_t channel_count = 0;
  double frame_time = 0.0;     // seconds
  std::vector<double> values;  // frame-major, channel_count per frame

  std::size_t frame_count() const { return channel_count ? values.size() / channel_count : 0; }
  std::span<const double> frame(std::size_t i) const {
    return {values.data() + i * channel_count, channel_count};
  }
  int find_joint(std::string_view name) const;

  // Local transform of a joint in one frame. Position channels replace the matching
  // OFFSET component (the convention of every 6-channel exporter we know, Blender's
  // importer included); rotation channels compose in the order listed.
  Pose local_pose(std::size_t joint, std::span<const double> frame) const;

  // World poses of every joint in one frame, in file units.
  void world_poses(std::span<const double> frame, std::vector<Pose>& out) const;
};

}  // namespace sparsebody
