#include "publish/bvh_recorder.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/spsc_queue.hpp"
#include "mocap/bvh_writer.hpp"

namespace sparsebody {

namespace {

constexpr std::size_t kQueueTicks = 512;
// "Frames: " is followed by a field this wide, rewritten in place by close().
constexpr int kCountWidth = 12;

struct RecordedTick {
  MotionFrame frame;
  Skeleton skeleton;
};

class BvhRecorder final : public Publisher {
 public:
  BvhRecorder(std::FILE* file, const BvhRecorderOptions& o)
      : file_(file), options_(o), formatter_(o.unit), writer_([this] { write_loop(); }) {}

  ~BvhRecorder() override { (void)close(); }

  std::string_view kind() const override { return "bvh"; }
  const std::string& target() const override { return options_.path; }

  void publish(const TrackerTick& tick, const PublishContext& context) noexcept override {
    RecordedTick& r = staged_;
    r.frame.root_position = tick.body.world[0].position;
    r.frame.local_rotations = tick.body.local_rotations;
    r.skeleton = *context.skeleton;
    bool queued = queue_.push(r);
    while (!queued && context.offline &&
           !(context.stopping && context.stopping->load(std::memory_order_relaxed))) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      queued = queue_.push(r);
    }
    if (queued)
      ticks_.fetch_add(1, std::memory_order_relaxed);
    else
      dropped_.fetch_add(1, std::memory_order_relaxed);
  }

  PublisherStats stats() const noexcept override {
    PublisherStats s;
    s.ticks = ticks_.load(std::memory_order_relaxed);
    s.dropped = dropped_.load(std::memory_order_relaxed);
    return s;
  }

  Status close() override {
    if (!file_) return status_;
    stop_.store(true, std::memory_order_release);
    if (writer_.joinable()) writer_.join();
    while (drain() > 0) {
    }
    if (frames_ == 0) {  // nothing recorded (stopped at once, or a start that failed)
      std::fclose(file_);
      file_ = nullptr;
      std::remove(options_.path.c_str());
      return status_;
    }
    if (std::fseek(file_, count_offset_, SEEK_SET) != 0 ||
        std::fprintf(file_, "%-*llu", kCountWidth, static_cast<unsigned long long>(frames_)) < 0)
      fail("cannot write the frame count");
    if (std::fclose(file_) != 0) fail("cannot close the file");
    file_ = nullptr;
    return status_;
  }

 private:
  void write_loop() {
    while (!stop_.load(std::memory_order_acquire))
      if (drain() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // Writes what is queued; returns how many ticks.
  std::size_t drain() {
    RecordedTick r;
    line_.clear();
    std::size_t n = 0;
    while (n < kQueueTicks && queue_.pop(r)) {
      ++n;
      if (!header_written_) write_header(r.skeleton);
      formatter_.append(r.frame, line_);
      ++frames_;
    }
    if (!line_.empty() && std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size())
      fail("cannot write frames");
    std::fflush(file_);
    return n;
  }

  void write_header(const Skeleton& skeleton) {
    std::string head = format_bvh_hierarchy(skeleton, options_.unit);
    head += "MOTION\nFrames: ";
    std::fputs(head.c_str(), file_);
    count_offset_ = std::ftell(file_);
    std::fprintf(file_, "%-*d\nFrame Time: %.9f\n", kCountWidth, 0, 1.0 / options_.frame_rate);
    header_written_ = true;
  }

  void fail(const char* what) {
    if (status_) status_ = Error{options_.path + ": " + what + ": " + std::strerror(errno)};
  }

  std::FILE* file_;
  BvhRecorderOptions options_;
  BvhFrameFormatter formatter_;
  SpscQueue<RecordedTick, kQueueTicks> queue_;
  RecordedTick staged_;
  std::string line_;
  bool header_written_ = false;
  long count_offset_ = 0;
  std::uint64_t frames_ = 0;
  Status status_ = Ok{};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> ticks_{0}, dropped_{0};
  std::thread writer_;  // last: it starts once everything it uses is built
};

}  // namespace

Result<std::unique_ptr<Publisher>> create_bvh_recorder(const BvhRecorderOptions& options) {
  if (!(options.frame_rate > 0.0)) return Error{"bvh: the frame rate must be positive"};
  BvhRecorderOptions o = options;
  // "x" (C11): create, never open an existing file, so that no other recording is lost.
  std::FILE* f = std::fopen(o.path.c_str(), o.overwrite ? "w" : "wx");
  const std::filesystem::path wanted(options.path);
  for (int n = 2; !f && !o.overwrite && errno == EEXIST && n < 10000; ++n) {
    o.path = (wanted.parent_path() / (wanted.stem().string() + "-" + std::to_string(n) +
                                      wanted.extension().string()))
                 .string();
    f = std::fopen(o.path.c_str(), "wx");
  }
  if (!f)
    return Error{"bvh: cannot create " + o.path + ": " + std::strerror(errno) +
                 "; check that its folder exists and is writable"};
  return std::unique_ptr<Publisher>(new BvhRecorder(f, o));
}

}  // namespace sparsebody
