// Test support: OSC datagrams decoded by liblo (lo_message_deserialise), an implementation
// independent of ours, so that what our encoder writes is checked against a real reader.
#pragma once

#include <lo/lo.h>

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace sparsebody::testing {

struct OscArg {
  char type = 0;
  std::int64_t i = 0;
  double f = 0.0;
  std::string s;
};

struct OscMessage {
  std::string address;
  std::string types;  // without the comma
  std::vector<OscArg> args;
};

inline bool decode_osc_message(const std::byte* data, std::size_t size, OscMessage& out) {
  std::vector<std::byte> copy(data, data + size);  // liblo may touch the buffer
  int result = 0;
  lo_message m = lo_message_deserialise(copy.data(), copy.size(), &result);
  if (!m) return false;
  out.address = std::string(reinterpret_cast<const char*>(data), strnlen(reinterpret_cast<const char*>(data), size));
  out.types = lo_message_get_types(m);
  lo_arg** argv = lo_message_get_argv(m);
  out.args.clear();
  for (std::size_t k = 0; k < out.types.size(); ++k) {
    OscArg a;
    a.type = out.types[k];
    // liblo's arguments point into the message, 4-byte aligned, while its lo_arg union is
    // 8-byte aligned: copy the bytes out instead of reading through the union.
    const void* raw = argv[k];
    switch (a.type) {
      case 'i': {
        std::int32_t v;
        std::memcpy(&v, raw, sizeof v);
        a.i = v;
        break;
      }
      case 'h': {
        std::int64_t v;
        std::memcpy(&v, raw, sizeof v);
        a.i = v;
        break;
      }
      case 'f': {
        float v;
        std::memcpy(&v, raw, sizeof v);
        a.f = static_cast<double>(v);
        break;
      }
      case 's': a.s = static_cast<const char*>(raw); break;
      default: break;
    }
    out.args.push_back(a);
  }
  lo_message_free(m);
  return true;
}

inline std::uint32_t be32(const std::byte* p) {
  return (std::to_integer<std::uint32_t>(p[0]) << 24) | (std::to_integer<std::uint32_t>(p[1]) << 16) |
         (std::to_integer<std::uint32_t>(p[2]) << 8) | std::to_integer<std::uint32_t>(p[3]);
}

// A bundle's elements (or a bare message as one element); false if malformed.
inline bool decode_osc_packet(std::span<const std::byte> d, std::vector<OscMessage>& out) {
  if (d.size() >= 16 && std::memcmp(d.data(), "#bundle", 8) == 0) {
    std::size_t at = 16;
    while (at < d.size()) {
      if (at + 4 > d.size()) return false;
      const std::size_t n = be32(d.data() + at);
      at += 4;
      if (at + n > d.size()) return false;
      OscMessage m;
      if (!decode_osc_message(d.data() + at, n, m)) return false;
      out.push_back(std::move(m));
      at += n;
    }
    return true;
  }
  OscMessage m;
  if (!decode_osc_message(d.data(), d.size(), m)) return false;
  out.push_back(std::move(m));
  return true;
}

}  // namespace sparsebody::testing
