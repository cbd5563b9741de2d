#include "model/model_catalog.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace sparsebody {

bool is_shipped_model_name(const std::string& name) {
  for (std::string_view n : kShippedModelNames)
    if (n == name) return true;
  return false;
}

namespace {

// The installed weights beside `file`, `relative` to its folder ("" when none are there).
std::string installed_weights(const std::filesystem::path& file, const char* relative) {
  std::error_code ec;
  const auto dir = (file.parent_path() / relative).lexically_normal();
  return std::filesystem::is_directory(dir, ec) ? dir.string() : std::string{};
}

}  // namespace

std::string model_dir() {
  if (const char* d = std::getenv("SPARSEBODY_MODEL_DIR")) return d;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  // The file this code was loaded from: libsparsebody.so in another program (its libdir),
  // else the running binary (its bindir).
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&model_dir), &self) != 0 && self.dli_fname != nullptr &&
      self.dli_fname[0] == '/' && std::filesystem::path(self.dli_fname) != exe) {
    if (auto dir = installed_weights(self.dli_fname, SPARSEBODY_LIB_TO_WEIGHTS); !dir.empty()) return dir;
  }
  if (!ec)
    if (auto dir = installed_weights(exe, SPARSEBODY_BIN_TO_WEIGHTS); !dir.empty()) return dir;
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
