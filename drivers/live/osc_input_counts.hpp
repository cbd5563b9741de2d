// What a source that reads OSC datagrams (VMC input, VRChat) counts of the messages it
// could not use, and how its health detail says so. `Refusal` is the driver's reasons for
// refusing a well-formed message; to_string(Refusal) names one.
#pragma once

#include <cstdint>

#include "core/fixed_text.hpp"
#include "core/osc_reader.hpp"

namespace sparsebody {

template <class Refusal>
struct OscInputCounts {
  std::uint64_t ignored = 0;    // well formed, of no use to a device source
  std::uint64_t refused = 0;    // a device message with bad values
  std::uint64_t unknown = 0;    // an address that has no business on this port
  std::uint64_t malformed = 0;  // not OSC at all
  Refusal last_refusal{};
  OscError last_malformed = OscError::none;

  std::uint64_t total() const noexcept { return ignored + refused + unknown + malformed; }
  void refuse(Refusal why) noexcept {
    ++refused;
    last_refusal = why;
  }
  void malformed_packet(OscError why) noexcept {
    ++malformed;
    last_malformed = why;
  }
  // "<sep>refused 3 (why), unknown 2, malformed 1 (why)"; nothing when there is none.
  void describe(FixedText<>& d, const char* sep) const noexcept {
    if (refused > 0) {
      d << sep << "refused " << refused << " (" << to_string(last_refusal) << ")";
      sep = ", ";
    }
    if (unknown > 0) {
      d << sep << "unknown " << unknown;
      sep = ", ";
    }
    if (malformed > 0)
      d << sep << "malformed " << malformed << " (" << to_string(last_malformed) << ")";
  }
};

}  // namespace sparsebody
