#include "model/model_catalog.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace sparsebody {

bool is_shipped_model_name(const std::string& name) {
  for (std::string_view n : kShippedModelNames)
    if (n == name) return true;
  return false;
}

std::string model_dir() {
  if (const char* d = std::getenv("SPARSEBODY_MODEL_DIR")) return d;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "sparsebody" / "weights";
    if (std::filesystem::is_directory(installed, ec)) return installed.string();
  }
  return SPARSEBODY_DEFAULT_MODEL_DIR;
}

std::string model_path(const std::string& name_or_path) {
  if (is_shipped_model_name(name_or_path) && name_or_path != "ik")
    return model_dir() + "/" + name_or_path + ".safetensors";
  return name_or_path;
}

Result<std::shared_ptr<const BodyModel>> load_model(const std::string& name_or_path) {
  if (name_or_path == "ik") return BodyModel::ik_baseline();
  return BodyModel::load(model_path(name_or_path));
}

}  // namespace sparsebody
