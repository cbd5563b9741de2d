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

// PREFIX/share/sparsebody/weights for a file installed as PREFIX/bin/X or PREFIX/lib/X.
std::string installed_weights_beside(const std::filesystem::path& file) {
  std::error_code ec;
  const auto dir = file.parent_path().parent_path() / "share" / "sparsebody" / "weights";
  return std::filesystem::is_directory(dir, ec) ? dir.string() : std::string{};
}

}  // namespace

std::string model_dir() {
  if (const char* d = std::getenv("SPARSEBODY_MODEL_DIR")) return d;
  // The file this code was loaded from: libsparsebody.so in another program, else (dladdr
  // names no shared object for the main program's code) the running binary.
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&model_dir), &self) != 0 && self.dli_fname != nullptr &&
      self.dli_fname[0] == '/') {
    if (auto dir = installed_weights_beside(self.dli_fname); !dir.empty()) return dir;
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    if (auto dir = installed_weights_beside(exe); !dir.empty()) return dir;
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
