// What every recorder (BVH, JSON Lines, CSV) shares: the pipeline thread only queues each
// tick (core/spsc_queue.hpp, about 17 s at 30 Hz; a full queue drops the tick and counts
// it, except offline, where it waits for room); a writer thread of the recorder's own
// formats and writes the lines, so a slow disk never holds a tick. The file is written as
// it grows, flushed after every batch. A recorder closed before any tick removes its file.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "core/forward_kinematics.hpp"
#include "core/motion.hpp"
#include "pipeline/aligned_frame.hpp"
#include "publish/publisher.hpp"

namespace sparsebody {

// What a recorder keeps of a tick.
struct RecordedTick {
  TimeNs t_ns = 0;
  std::uint64_t index = 0;  // tick number in its stream
  std::uint64_t stream = 0;
  bool valid = false;  // body.valid
  MotionFrame frame;   // root position and local rotations
  JointPoses world;    // every joint in the world frame
  AlignedFrame devices;
  Skeleton skeleton;  // the one the body was computed on
};

// How one file format writes ticks; called on the recorder's writer thread only.
class TickFormat {
 public:
  virtual ~TickFormat() = default;
  // Before the first tick, at the start of the file.
  virtual void header(const RecordedTick& first, std::string& out) = 0;
  virtual void append(const RecordedTick& tick, std::string& out) = 0;
  // After the last tick, with everything written: a format with a count in its header
  // (BVH) rewrites it here. An error message, or "" when done.
  virtual std::string finish(std::FILE* /*file*/, std::uint64_t /*ticks*/) { return {}; }
};

struct FileRecorderOptions {
  std::string_view kind;  // "bvh", "json", "csv": the publisher's kind()
  std::string path;
  // false: an existing file is kept and the recording goes to the first free
  // "<stem>-N<ext>" beside it (what the daemon does, so that a restart or a reload never
  // truncates a recording); target() names the file written.
  bool overwrite = true;
};

// An Error naming the file when it cannot be created.
Result<std::unique_ptr<Publisher>> create_file_recorder(const FileRecorderOptions& options,
                                                        std::unique_ptr<TickFormat> format);

}  // namespace sparsebody
