// Whole-file reads and writes with errors that name the path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace sparsebody {

// A folder is refused by name ("is a directory"): an ifstream opens one and then fails
// while reading, which would otherwise surface as an exception or an empty file.
Result<std::string> read_text_file(const std::string& path);
Result<std::vector<std::uint8_t>> read_binary_file(const std::string& path);
Status write_text_file(const std::string& path, const std::string& contents);
// Writes PATH.partial and renames it over `path`: a crash or a full disk leaves the old
// file whole, never a cut-off one. A symlink's target is replaced (the link stays); a path
// that is not a regular file (/dev/null, a pipe) is written directly.
Status replace_text_file(const std::string& path, const std::string& contents);
// What replace_text_file renames over for `path`, or nullopt when it writes it directly.
std::optional<std::string> replacement_file(const std::string& path);
// Renames a finished `temp` over `target` (removing `temp` if it cannot); errors name `shown`.
Status rename_replacement(const std::string& temp, const std::string& target, const std::string& shown);

}  // namespace sparsebody
