#include "core/ip_address.hpp"

#include <arpa/inet.h>

#include <cstring>
#include <string>

namespace sparsebody {

bool is_ip_address(std::string_view text) {
  const std::string s(text);
  in6_addr v6{};
  in_addr v4{};
  return inet_pton(AF_INET, s.c_str(), &v4) == 1 || inet_pton(AF_INET6, s.c_str(), &v6) == 1;
}

bool is_loopback_address(std::string_view text) {
  const std::string s(text);
  in_addr v4{};
  if (inet_pton(AF_INET, s.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, s.c_str(), &v6) != 1) return false;
  static const in6_addr loopback = IN6ADDR_LOOPBACK_INIT;
  if (std::memcmp(&v6, &loopback, sizeof v6) == 0) return true;
  return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
}

}  // namespace sparsebody
