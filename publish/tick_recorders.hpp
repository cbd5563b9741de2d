// Records every tick as text that tests in any language can assert on (docs/replay-output.md):
// JSON Lines, one object a line (time, stream, validity, the 22 joints' world positions and
// rotations and local rotations, the devices' poses and states), described by the JSON
// Schema docs/schema/ticks-v1.schema.json; or CSV, one row a tick, the same values less the
// local rotations. Metres and unit quaternions (w, x, y, z) in the input's world frame,
// numbers at round-trip precision. Queued and written off the pipeline thread
// (publish/file_recorder.hpp); a file cut off by a crash keeps every line written
// before it (only the last can be cut short).
#pragma once

#include <memory>
#include <string>

#include "publish/publisher.hpp"

namespace sparsebody {

// The "version" every JSON line carries; a change that could break a reader raises it.
inline constexpr int kTickJsonVersion = 1;

struct TickRecorderOptions {
  std::string path;
  bool overwrite = true;  // as BvhRecorderOptions::overwrite
};

// An Error naming the file when it cannot be created.
Result<std::unique_ptr<Publisher>> create_json_lines_recorder(const TickRecorderOptions& options);
Result<std::unique_ptr<Publisher>> create_csv_recorder(const TickRecorderOptions& options);

}  // namespace sparsebody
