// BVH parser. Accepts any valid file (any channel order, 0/3/6 channels per joint,
// End Sites, CRLF or LF, tabs or spaces); every malformed input is an Error naming
// the file and line.
#pragma once

#include <string>
#include <string_view>

#include "core/result.hpp"
#include "mocap/bvh_document.hpp"

namespace sparsebody {

Result<BvhDocument> parse_bvh(std::string_view text, std::string_view source_name);
Result<BvhDocument> read_bvh_file(const std::string& path);

}  // namespace sparsebody
