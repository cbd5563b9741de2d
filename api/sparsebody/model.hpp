// A loaded model: the network's weights, read and checked once, immutable afterwards and
// shared. One Model serves any number of trackers, on any threads.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "sparsebody/export.hpp"
#include "sparsebody/result.hpp"

namespace sparsebody::api {

struct ModelInfo {
  std::string kind;      // "sparsebody", "lstm", "avatarposer" or "ik"
  std::string path;      // the weight file ("" for the built-in IK baseline)
  double rate_hz = 0.0;  // the tick rate it was trained at; its trackers run at it
  std::size_t parameters = 0;
  std::string written_by;  // the sparsebody version that exported it ("" if not recorded)
  std::string data_hash;   // the training data's hash, as recorded in the file
};

class SPARSEBODY_API Model {
 public:
  // A shipped model by name ("sparsebody", the default; "lstm", "avatarposer"; "ik", the
  // non-learnt baseline) or a weight file's path. Names resolve in $SPARSEBODY_MODEL_DIR if
  // set, else in share/sparsebody/weights of the prefix libsparsebody is installed in.
  static Result<Model> load(const std::string& name_or_path);

  const ModelInfo& info() const noexcept;

 private:
  struct Impl;
  friend struct ModelAccess;  // the library's own code reaches the network through it
  explicit Model(std::shared_ptr<const Impl> impl) noexcept : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace sparsebody::api
