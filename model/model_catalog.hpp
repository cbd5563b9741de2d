// The shipped models by name: sparsebody (the default), lstm and avatarposer resolve to
// weight files, ik to the built-in baseline; anything else is a path. The weight folder is
// $SPARSEBODY_MODEL_DIR if set, else an installed tree's share/sparsebody/weights next to
// the running binary, else this source tree's model/weights.
#pragma once

#include <array>
#include <memory>
#include <string_view>
#include <string>

#include "model/body_model.hpp"

namespace sparsebody {

inline constexpr std::array<std::string_view, 4> kShippedModelNames = {"sparsebody", "lstm",
                                                                      "avatarposer", "ik"};
bool is_shipped_model_name(const std::string& name);
std::string model_dir();
std::string model_path(const std::string& name_or_path);
Result<std::shared_ptr<const BodyModel>> load_model(const std::string& name_or_path);

}  // namespace sparsebody
