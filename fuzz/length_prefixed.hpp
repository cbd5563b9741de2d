// Splits a fuzzer's input into pieces the way a device hands over data: one length byte,
// then that many bytes (plus `extra`: 1 makes the length 1 to 256), the last piece cut to
// what is left. The transfers of a USB device, the reports of a HID one.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sparsebody::fuzz {

template <class Piece>
void for_each_length_prefixed(const std::uint8_t* data, std::size_t size, std::size_t extra, Piece&& piece) {
  std::size_t at = 0;
  while (at < size) {
    const std::size_t n = std::min<std::size_t>(std::size_t{data[at]} + extra, size - at - 1);
    piece(std::span<const std::uint8_t>(data + at + 1, n));
    at += 1 + n;
  }
}

}  // namespace sparsebody::fuzz
