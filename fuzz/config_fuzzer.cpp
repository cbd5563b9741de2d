// sparsebodyd's config validation (daemon/config.hpp) on arbitrary text, as
// `sparsebodyd --check-config` and a reload read a hand-edited file: every mistake must
// be an Error of lines "FILE:LINE: KEY: ...", never a crash or an exception.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "daemon/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string file = "/fuzz/sparsebodyd.toml";
  auto config = parse_daemon_config(text, file);
  if (config) return 0;
  // Each line of the message is one mistake and names the file first.
  const std::string& m = config.error().message;
  std::size_t start = 0;
  while (start < m.size()) {
    const std::size_t end = std::min(m.find('\n', start), m.size());
    if (m.compare(start, file.size(), file) != 0) std::abort();
    start = end + 1;
  }
  return 0;
}
