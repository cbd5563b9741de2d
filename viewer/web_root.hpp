// Where the viewer's page is on disk, and which file a request names. The page is
// viewer/web (index.html, viewer.js, style.css) with three.js from npm in its node_modules
// (scripts/install-deps.sh runs `npm ci` there; `cmake --install` copies what the page
// loads to share/sparsebody/viewer). Nothing is fetched from the internet.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace sparsebody {

// The page's folder: `configured` when given ([viewer] root, --root), else
// $SPARSEBODY_VIEWER_DIR, else the installed share/sparsebody/viewer beside the binary,
// else this source tree's viewer/web. An Error when it lacks index.html or three.js,
// saying how to get them.
Result<std::filesystem::path> find_web_root(const std::string& configured);

// The file a request's target names under `root`, or nullopt for a target that is not a
// plain path of the page's files: only [A-Za-z0-9._-] segments, no "..", no hidden names,
// no query. "/" is index.html; /vendor/three/... is three.js (node_modules/three/...).
std::optional<std::filesystem::path> resolve_web_file(const std::filesystem::path& root,
                                                      std::string_view target);

// text/html, text/javascript, ... from the file's extension.
std::string_view web_content_type(const std::filesystem::path& file);

}  // namespace sparsebody
