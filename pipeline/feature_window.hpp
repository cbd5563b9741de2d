// The last N feature frames (N = 60 for the model), oldest first. Fixed capacity:
// nothing is allocated per frame.
#pragma once

#include <array>
#include <cstddef>

#include "pipeline/features.hpp"

namespace sparsebody {

template <std::size_t N>
class FeatureWindow {
 public:
  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool full() const { return size_ == N; }
  void clear() {
    size_ = 0;
    head_ = 0;
  }

  void push(const FeatureFrame& f) {
    frames_[(head_ + size_) % N] = f;
    if (size_ < N)
      ++size_;
    else
      head_ = (head_ + 1) % N;
  }

  const FeatureFrame& operator[](std::size_t i) const { return frames_[(head_ + i) % N]; }
  const FeatureFrame& newest() const { return (*this)[size_ - 1]; }

  // Oldest-first copy into a caller's contiguous [size() x 54] buffer.
  void copy_to(float* dst) const {
    for (std::size_t i = 0; i < size_; ++i)
      for (std::size_t k = 0; k < kFeatureCount; ++k) dst[i * kFeatureCount + k] = (*this)[i][k];
  }

 private:
  std::array<FeatureFrame, N> frames_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

using ModelWindow = FeatureWindow<kWindowTicks>;

}  // namespace sparsebody
