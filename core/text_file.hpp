// Whole-file reads and writes with errors that name the path.
#pragma once

#include <string>

#include "core/result.hpp"

namespace sparsebody {

Result<std::string> read_text_file(const std::string& path);
Status write_text_file(const std::string& path, const std::string& contents);

}  // namespace sparsebody
