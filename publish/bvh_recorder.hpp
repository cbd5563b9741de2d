// Records the estimated body as a BVH file that Blender, MotionBuilder and our own importer
// read (mocap/bvh_writer.hpp: product.md's joint names, Z X Y rotation channels, the
// canonical skeleton's hierarchy in the first tick's proportions, centimetres by default).
//
// Queued and written off the pipeline thread (publish/file_recorder.hpp). The file is valid
// as it grows except for its frame count, which close() writes (and a recorder killed
// before close leaves as 0).
#pragma once

#include <memory>
#include <string>

#include "mocap/length_units.hpp"
#include "publish/publisher.hpp"

namespace sparsebody {

struct BvhRecorderOptions {
  std::string path;
  // false: an existing file is kept and the recording goes to the first free
  // "<stem>-N<ext>" beside it (what the daemon does, so that a restart or a reload never
  // truncates a recording); target() names the file written.
  bool overwrite = true;
  LengthUnit unit = LengthUnit::centimetres;
  double frame_rate = 30.0;  // the tracker's tick rate
};

// An Error naming the file when it cannot be created.
Result<std::unique_ptr<Publisher>> create_bvh_recorder(const BvhRecorderOptions& options);

}  // namespace sparsebody
