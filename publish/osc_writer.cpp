#include "publish/osc_writer.hpp"

#include <bit>
#include <cstring>

namespace sparsebody {

namespace {

std::size_t padded(std::size_t n) { return (n + 4) & ~std::size_t{3}; }  // with its NUL

}  // namespace

OscMessageWriter::OscMessageWriter(std::span<std::byte> out, std::string_view address,
                                   std::string_view tags) noexcept
    : out_(out), tags_(tags) {
  if (address.empty() || address.front() != '/') ok_ = false;
  put_padded_string(address);
  // The tag string with its leading comma, padded like any string.
  const std::size_t n = padded(tags.size() + 1);
  if (size_ + n > out_.size()) {
    ok_ = false;
    return;
  }
  std::memset(out_.data() + size_, 0, n);
  out_[size_] = std::byte{','};
  std::memcpy(out_.data() + size_ + 1, tags.data(), tags.size());
  size_ += n;
}

bool OscMessageWriter::expect(char tag) noexcept {
  if (!ok_ || next_tag_ >= tags_.size() || tags_[next_tag_] != tag) {
    ok_ = false;
    return false;
  }
  ++next_tag_;
  return true;
}

void OscMessageWriter::put_be32(std::uint32_t v) noexcept {
  if (size_ + 4 > out_.size()) {
    ok_ = false;
    return;
  }
  for (int k = 3; k >= 0; --k) out_[size_++] = static_cast<std::byte>(v >> (8 * k));
}

void OscMessageWriter::put_padded_string(std::string_view v) noexcept {
  const std::size_t n = padded(v.size());
  if (!ok_ || size_ + n > out_.size() || v.find('\0') != std::string_view::npos) {
    ok_ = false;
    return;
  }
  std::memset(out_.data() + size_, 0, n);
  std::memcpy(out_.data() + size_, v.data(), v.size());
  size_ += n;
}

OscMessageWriter& OscMessageWriter::i(std::int32_t v) noexcept {
  if (expect('i')) put_be32(static_cast<std::uint32_t>(v));
  return *this;
}

OscMessageWriter& OscMessageWriter::h(std::int64_t v) noexcept {
  if (expect('h')) {
    const auto u = static_cast<std::uint64_t>(v);
    put_be32(static_cast<std::uint32_t>(u >> 32));
    put_be32(static_cast<std::uint32_t>(u));
  }
  return *this;
}

OscMessageWriter& OscMessageWriter::f(float v) noexcept {
  if (expect('f')) put_be32(std::bit_cast<std::uint32_t>(v));
  return *this;
}

OscMessageWriter& OscMessageWriter::s(std::string_view v) noexcept {
  if (expect('s')) put_padded_string(v);
  return *this;
}

std::span<const std::byte> OscMessageWriter::bytes() const noexcept {
  if (!ok()) return {};
  return {out_.data(), size_};
}

void OscBundler::begin() noexcept {
  static constexpr char kTag[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};
  std::memcpy(buffer_.data(), kTag, 8);
  // Timetag 1: "immediately" (OSC 1.0); receivers apply a bundle when it arrives.
  std::memset(buffer_.data() + 8, 0, 8);
  buffer_[15] = std::byte{1};
  size_ = kHeaderBytes;
}

void OscBundler::append(std::span<const std::byte> message) noexcept {
  const auto n = static_cast<std::uint32_t>(message.size());
  for (int k = 3; k >= 0; --k) buffer_[size_++] = static_cast<std::byte>(n >> (8 * k));
  std::memcpy(buffer_.data() + size_, message.data(), message.size());
  size_ += message.size();
}

}  // namespace sparsebody
