// Records the estimated body as a BVH file that Blender, MotionBuilder and our own importer
// read (mocap/bvh_writer.hpp: product.md's joint names, Z X Y rotation channels, the
// canonical skeleton's hierarchy in the first tick's proportions, centimetres by default).
//
// The pipeline thread only queues each tick's pose (core/spsc_queue.hpp, about 17 s at
// 30 Hz; a full queue drops the tick and counts it); a writer thread of the recorder's own
// formats and writes the lines, so a slow disk never holds a tick. The file is valid as it
// grows except for its frame count, which close() writes (and a recorder killed before
// close leaves as 0). A recorder closed before any tick removes its file.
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
