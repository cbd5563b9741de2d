// A line of text in a fixed buffer, for real-time code that describes its state (a live
// source's health detail): appending past the end truncates, never allocates.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace sparsebody {

template <std::size_t Capacity = 256>
class FixedText {
 public:
  void clear() noexcept { size_ = 0; }
  FixedText& operator<<(std::string_view s) noexcept {
    const std::size_t n = std::min(s.size(), text_.size() - size_);
    std::copy_n(s.begin(), n, text_.begin() + static_cast<std::ptrdiff_t>(size_));
    size_ += n;
    return *this;
  }
  FixedText& operator<<(std::uint64_t v) noexcept {
    std::array<char, 24> digits{};
    const auto end = std::to_chars(digits.data(), digits.data() + digits.size(), v).ptr;
    return *this << std::string_view(digits.data(), static_cast<std::size_t>(end - digits.data()));
  }
  std::string_view view() const noexcept { return {text_.data(), size_}; }

 private:
  std::array<char, Capacity> text_{};
  std::size_t size_ = 0;
};

}  // namespace sparsebody
