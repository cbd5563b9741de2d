// Test support: OSC packets encoded by liblo (lo_message_serialise, lo_bundle_serialise),
// an encoder independent of ours, to check core/osc_reader against; and a UDP socket to
// send them to the VMC input source over loopback.
#pragma once

#include <arpa/inet.h>
#include <lo/lo.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace sparsebody::testing {

// liblo's LO_TT_IMMEDIATE is a C99 compound literal, which C++ does not have (clang says so).
inline const lo_timetag kLoImmediate{0U, 1U};


using Bytes = std::vector<std::byte>;

// Serialises and frees `m`.
inline Bytes serialise(lo_message m, const char* path) {
  std::size_t n = lo_message_length(m, path);
  Bytes out(n);
  lo_message_serialise(m, path, out.data(), &n);
  out.resize(n);
  lo_message_free(m);
  return out;
}

// Serialises `b`; frees it, the messages and the bundles added to it.
inline Bytes serialise(lo_bundle b) {
  std::size_t n = lo_bundle_length(b);
  Bytes out(n);
  lo_bundle_serialise(b, out.data(), &n);
  out.resize(n);
  lo_bundle_free_recursive(b);
  return out;
}

// A VMC device-pose message: serial and seven floats (Unity's frame, q as x, y, z, w).
inline lo_message vmc_pose(const char* serial, std::initializer_list<float> values) {
  lo_message m = lo_message_new();
  lo_message_add_string(m, serial);
  for (const float v : values) lo_message_add_float(m, v);
  return m;
}

inline Bytes vmc_pose_packet(const char* address, const char* serial, std::initializer_list<float> values) {
  return serialise(vmc_pose(serial, values), address);
}

inline Bytes bytes_of(std::string_view s) {
  Bytes out(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) out[k] = static_cast<std::byte>(s[k]);
  return out;
}

// A UDP socket connected to 127.0.0.1:port.
class UdpSender {
 public:
  explicit UdpSender(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~UdpSender() { ::close(fd_); }
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  bool send(std::span<const std::byte> d) const {
    return ::send(fd_, d.data(), d.size(), 0) == static_cast<ssize_t>(d.size());
  }

 private:
  int fd_ = -1;
};

// The port in a source's info().name ("VMC input on 127.0.0.1:PORT").
inline std::uint16_t port_of(const std::string& name) {
  return static_cast<std::uint16_t>(std::stoi(name.substr(name.rfind(':') + 1)));
}

}  // namespace sparsebody::testing
