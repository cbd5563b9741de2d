#include "viewer/view_access.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>

#include "core/ip_address.hpp"

namespace sparsebody {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// The name in a Host header ("127.0.0.1:39545", "[::1]:39545", "localhost"), or nullopt.
std::optional<std::string_view> host_name(std::string_view header) {
  std::string_view name = header, port;
  if (header.starts_with('[')) {
    const std::size_t close = header.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    name = header.substr(1, close - 1);
    const std::string_view rest = header.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return std::nullopt;
      port = rest.substr(1);
    }
  } else if (const std::size_t colon = header.find(':'); colon != std::string_view::npos) {
    name = header.substr(0, colon);
    port = header.substr(colon + 1);
    if (port.find(':') != std::string_view::npos) return std::nullopt;
  }
  if (name.empty() || !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return name;
}

bool is_loopback_name(std::string_view name) {
  return iequals(name, "localhost") || is_loopback_address(name);
}

}  // namespace

bool allowed_view_host(std::string_view header, std::string_view listen_host) {
  const auto name = host_name(header);
  if (!name) return false;
  if (!iequals(*name, "localhost") && !is_ip_address(*name)) return false;
  return !is_loopback_name(listen_host) || is_loopback_name(*name);
}

bool allowed_view_origin(std::string_view origin, std::string_view host_header) {
  if (origin.empty()) return true;
  for (const std::string_view scheme : {"http://", "https://"})
    if (origin.size() == scheme.size() + host_header.size() && iequals(origin.substr(0, scheme.size()), scheme) &&
        iequals(origin.substr(scheme.size()), host_header))
      return true;
  return false;
}

}  // namespace sparsebody
