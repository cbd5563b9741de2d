// OSC 1.0 encoding into caller-owned buffers: messages and bundles, nothing allocated.
//
// Why not liblo here: lo_message_new and every lo_message_add_* allocate (and realloc as a
// message grows), which would put heap allocations on every tick of the daemon's path
// from sample to datagram. The encoder is small and the format fixed (OSC 1.0: big-endian
// int32/int64/float32, NUL-terminated strings padded to 4 bytes, "#bundle" + timetag +
// size-prefixed elements); the tests decode everything it writes with liblo
// (lo_message_deserialise) and the end-to-end tests receive it with liblo's oscdump.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace sparsebody {

// One message: the address and its type tags first, then exactly one argument per tag.
// Anything that does not fit the buffer, or an argument that does not match its tag,
// makes the message bad (ok() false) instead of writing past the end.
class OscMessageWriter {
 public:
  // `tags` without the leading comma, e.g. "sfffffff".
  OscMessageWriter(std::span<std::byte> out, std::string_view address, std::string_view tags) noexcept;

  OscMessageWriter& i(std::int32_t v) noexcept;
  OscMessageWriter& h(std::int64_t v) noexcept;
  OscMessageWriter& f(float v) noexcept;
  OscMessageWriter& s(std::string_view v) noexcept;

  // Every tag has its argument and everything fitted.
  bool ok() const noexcept { return ok_ && next_tag_ == tags_.size(); }
  // The encoded message (empty unless ok()).
  std::span<const std::byte> bytes() const noexcept;

 private:
  bool expect(char tag) noexcept;
  void put_padded_string(std::string_view v) noexcept;
  void put_be32(std::uint32_t v) noexcept;

  std::span<std::byte> out_;
  std::size_t size_ = 0;
  std::string_view tags_;
  std::size_t next_tag_ = 0;
  bool ok_ = true;
};

// Packs messages into bundles of at most `max_bytes` each ("#bundle", timetag 1 =
// immediately, then each element prefixed with its int32 size). When a message does not
// fit the bundle being built, that bundle is handed to `emit` and a new one begins.
class OscBundler {
 public:
  static constexpr std::size_t kHeaderBytes = 16;

  explicit OscBundler(std::span<std::byte> buffer) noexcept : buffer_(buffer) {}

  // False (and nothing added) for a message that could never fit one bundle.
  template <class Emit>
  bool add(std::span<const std::byte> message, Emit&& emit) noexcept {
    if (kHeaderBytes + 4 + message.size() > buffer_.size()) return false;
    if (size_ != 0 && size_ + 4 + message.size() > buffer_.size()) flush(emit);
    if (size_ == 0) begin();
    append(message);
    return true;
  }
  template <class Emit>
  void flush(Emit&& emit) noexcept {
    if (size_ > kHeaderBytes) emit(std::span<const std::byte>(buffer_.data(), size_));
    size_ = 0;
  }

 private:
  void begin() noexcept;
  void append(std::span<const std::byte> message) noexcept;

  std::span<std::byte> buffer_;
  std::size_t size_ = 0;
};

}  // namespace sparsebody
