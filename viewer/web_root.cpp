#include "viewer/web_root.hpp"

#include <array>
#include <cstdlib>
#include <system_error>
#include <utility>

namespace sparsebody {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kThreePrefix = "/vendor/three/";
constexpr std::string_view kThreeModule = "node_modules/three/build/three.module.js";

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool safe_segment(std::string_view s) {
  if (s.empty() || s.front() == '.') return false;  // "..", hidden files
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

Result<fs::path> check_root(const fs::path& root, const std::string& from) {
  if (!is_file(root / "index.html"))
    return Error{"the viewer's page is not in " + root.string() + " (" + from +
                 "): it has no index.html; give the folder that holds viewer/web's files"};
  if (!is_file(root / kThreeModule))
    return Error{"the viewer's page in " + root.string() + " (" + from + ") lacks three.js (" +
                 std::string(kThreeModule) + "); run scripts/install-deps.sh, which runs `npm ci` in "
                 "viewer/web"};
  return root;
}

}  // namespace

Result<fs::path> find_web_root(const std::string& configured) {
  if (!configured.empty()) return check_root(configured, "as configured");
  if (const char* d = std::getenv("SPARSEBODY_VIEWER_DIR"); d != nullptr && *d != '\0')
    return check_root(d, "from SPARSEBODY_VIEWER_DIR");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = (exe.parent_path() / SPARSEBODY_BIN_TO_VIEWER).lexically_normal();
    if (is_file(installed / "index.html")) return check_root(installed, "installed");
  }
  return check_root(fs::path(SPARSEBODY_SOURCE_VIEWER_DIR), "the source tree's");
}

std::optional<fs::path> resolve_web_file(const fs::path& root, std::string_view target) {
  if (target.empty() || target.front() != '/') return std::nullopt;
  if (target == "/") return root / "index.html";
  fs::path file = root;
  std::string_view rest = target.substr(1);
  if (target.starts_with(kThreePrefix)) {
    file /= "node_modules/three";
    rest = target.substr(kThreePrefix.size());
  } else if (target.starts_with("/node_modules/")) {
    return std::nullopt;  // only three, under its own name
  }
  while (!rest.empty()) {
    const std::size_t slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    if (!safe_segment(segment)) return std::nullopt;
    file /= std::string(segment);
    if (slash == std::string_view::npos) break;
    rest = rest.substr(slash + 1);
    if (rest.empty()) return std::nullopt;  // a trailing '/': no listings
  }
  return file;
}

std::string_view web_content_type(const fs::path& file) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 9> kTypes = {{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
  }};
  const std::string ext = file.extension().string();
  for (const auto& [e, type] : kTypes)
    if (e == ext) return type;
  return "application/octet-stream";
}

}  // namespace sparsebody
