// Test support: the ports in a VRChat source's info().name, "VRChat on OSC HOST:P,
// OSCQuery http://HOST:H" (0 where one is missing). Plain parsing: GCC 12 warns falsely
// inside std::regex under the sanitizers.
#pragma once

#include <cstdint>
#include <string>

namespace sparsebody::testing {

struct VrchatPorts {
  std::uint16_t osc = 0, http = 0;
};

// The number after the last ':' of the `prefix`'s address, where `prefix` occurs.
inline std::uint16_t port_after(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  if (at == std::string::npos) return 0;
  const auto colon = text.find(':', at + prefix.size());
  if (colon == std::string::npos) return 0;
  std::size_t used = 0;
  try {
    const int port = std::stoi(text.substr(colon + 1), &used);
    return used > 0 && port > 0 && port < 65536 ? static_cast<std::uint16_t>(port) : 0;
  } catch (...) {
    return 0;
  }
}

inline VrchatPorts vrchat_ports(const std::string& name) {
  return {port_after(name, "OSC "), port_after(name, "OSCQuery http://")};
}

}  // namespace sparsebody::testing
