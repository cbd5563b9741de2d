// Fixed-capacity ring of one device's recent accepted samples, oldest first. Nothing is
// allocated after construction; when full, the oldest sample is overwritten.
#pragma once

#include <array>
#include <cstddef>

#include "core/device_sample.hpp"

namespace sparsebody {

template <std::size_t Capacity>
class SampleRing {
 public:
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  const DeviceSample& operator[](std::size_t i) const { return data_[(head_ + i) % Capacity]; }
  const DeviceSample& newest() const { return (*this)[size_ - 1]; }

  // Returns false when the ring was full and the oldest sample was dropped.
  bool push(const DeviceSample& s) {
    const bool had_room = size_ < Capacity;
    if (had_room) {
      data_[(head_ + size_) % Capacity] = s;
      ++size_;
    } else {
      data_[head_] = s;
      head_ = (head_ + 1) % Capacity;
    }
    return had_room;
  }

  void drop_oldest(std::size_t n) {
    n = n < size_ ? n : size_;
    head_ = (head_ + n) % Capacity;
    size_ -= n;
  }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  std::array<DeviceSample, Capacity> data_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace sparsebody
