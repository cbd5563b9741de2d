// Model names resolve to the shipped weight files: sparsebody, lstm, avatarposer (and ik,
// the built-in baseline). Anything else is a path.
#pragma once

#include <cstdlib>
#include <string>

#include "model/body_model.hpp"

namespace sparsebody::cli {

inline std::string model_dir() {
  if (const char* d = std::getenv("SPARSEBODY_MODEL_DIR")) return d;
  return SPARSEBODY_DEFAULT_MODEL_DIR;
}

inline std::string model_path(const std::string& name_or_path) {
  if (name_or_path == "sparsebody" || name_or_path == "lstm" || name_or_path == "avatarposer")
    return model_dir() + "/" + name_or_path + ".safetensors";
  return name_or_path;
}

inline Result<std::shared_ptr<const BodyModel>> load_model(const std::string& name_or_path) {
  if (name_or_path == "ik") return BodyModel::ik_baseline();
  return BodyModel::load(model_path(name_or_path));
}

}  // namespace sparsebody::cli
