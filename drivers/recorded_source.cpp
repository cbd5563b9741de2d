#include "drivers/recorded_source.hpp"

#include <algorithm>
#include <cmath>

namespace sparsebody {
namespace {

class RecordedSource final : public DeviceSource {
 public:
  RecordedSource(SourceInfo info, std::vector<DeviceSample> samples, const Playback& playback)
      : info_(std::move(info)), samples_(std::move(samples)), playback_(playback) {
    if (!(playback_.speed > 0.0) || !std::isfinite(playback_.speed)) playback_.speed = 1.0;
    for (const DeviceSample& s : samples_) info_.roles[index(s.device)] = true;
    if (!samples_.empty()) {
      const auto [lo, hi] = std::minmax_element(
          samples_.begin(), samples_.end(),
          [](const DeviceSample& a, const DeviceSample& b) { return a.t_ns < b.t_ns; });
      first_ = lo->t_ns;
      // One loop ends a millisecond after its last sample, so that the next one starts
      // after it for every device.
      loop_length_ = hi->t_ns - lo->t_ns + 1'000'000;
    }
  }

  const SourceInfo& info() const override { return info_; }

  std::size_t read(TimeNs now, std::span<DeviceSample> out) override {
    const bool real_time = playback_.pace == Playback::Pace::real_time;
    if (real_time && !started_) {
      started_ = true;
      start_ = now;
    }
    std::size_t n = 0;
    while (n < out.size() && !finished()) {
      if (next_ == samples_.size()) {  // a loop ends
        next_ = 0;
        shift_ += loop_length_;
      }
      DeviceSample s = samples_[next_];
      s.t_ns += shift_;
      if (real_time) {
        // In double, so that no `now` (kEndOfTime included) can overflow the mapping.
        const double at =
            static_cast<double>(start_) + static_cast<double>(s.t_ns - first_) / playback_.speed;
        if (at > static_cast<double>(now)) break;
        s.t_ns = static_cast<TimeNs>(std::llround(at));
      }
      ++next_;
      count(s);
      out[n++] = s;
    }
    return n;
  }

  bool replays_to_end() const override {
    return playback_.pace == Playback::Pace::as_fast_as_possible && !playback_.loop;
  }

  bool finished() const override {
    return samples_.empty() || (!playback_.loop && next_ == samples_.size());
  }

  SourceHealth health() const override {
    SourceHealth h;
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      h.roles[d].samples = counts_[d];
      if (counts_[d] > 1 && last_[d] > first_seen_[d])
        h.roles[d].rate_hz =
            static_cast<double>(counts_[d] - 1) / ns_to_seconds(last_[d] - first_seen_[d]);
    }
    h.finished = finished();
    return h;
  }

 private:
  void count(const DeviceSample& s) {
    const std::size_t d = index(s.device);
    if (counts_[d]++ == 0) first_seen_[d] = s.t_ns;
    last_[d] = s.t_ns;
  }

  SourceInfo info_;
  std::vector<DeviceSample> samples_;
  Playback playback_;
  std::size_t next_ = 0;
  TimeNs first_ = 0, loop_length_ = 0, shift_ = 0, start_ = 0;
  bool started_ = false;
  std::array<std::uint64_t, kDeviceCount> counts_{};
  std::array<TimeNs, kDeviceCount> first_seen_{}, last_{};
};

}  // namespace

std::unique_ptr<DeviceSource> create_recorded_source(SourceInfo info,
                                                     std::vector<DeviceSample> samples,
                                                     const Playback& playback) {
  return std::make_unique<RecordedSource>(std::move(info), std::move(samples), playback);
}

}  // namespace sparsebody
