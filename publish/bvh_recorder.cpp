#include "publish/bvh_recorder.hpp"

#include <fmt/format.h>

#include "mocap/bvh_writer.hpp"
#include "publish/file_recorder.hpp"

namespace sparsebody {

namespace {

// "Frames: " is followed by a field this wide, rewritten in place by finish().
constexpr int kCountWidth = 12;

class BvhFormat final : public TickFormat {
 public:
  BvhFormat(LengthUnit unit, double frame_rate)
      : unit_(unit), frame_rate_(frame_rate), formatter_(unit) {}

  void header(const RecordedTick& first, std::string& out) override {
    out += format_bvh_hierarchy(first.skeleton, unit_);
    out += "MOTION\nFrames: ";
    count_offset_ = static_cast<long>(out.size());  // the header opens the file
    fmt::format_to(std::back_inserter(out), "{:<{}}\nFrame Time: {:.9f}\n", 0, kCountWidth,
                   1.0 / frame_rate_);
  }

  void append(const RecordedTick& tick, std::string& out) override {
    formatter_.append(tick.frame, out);
  }

  std::string finish(std::FILE* file, std::uint64_t ticks) override {
    if (std::fseek(file, count_offset_, SEEK_SET) != 0 ||
        std::fprintf(file, "%-*llu", kCountWidth, static_cast<unsigned long long>(ticks)) < 0)
      return "cannot write the frame count";
    return {};
  }

 private:
  LengthUnit unit_;
  double frame_rate_;
  BvhFrameFormatter formatter_;
  long count_offset_ = 0;
};

}  // namespace

Result<std::unique_ptr<Publisher>> create_bvh_recorder(const BvhRecorderOptions& options) {
  if (!(options.frame_rate > 0.0)) return Error{"bvh: the frame rate must be positive"};
  return create_file_recorder({"bvh", options.path, options.overwrite},
                              std::make_unique<BvhFormat>(options.unit, options.frame_rate));
}

}  // namespace sparsebody
