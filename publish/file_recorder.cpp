#include "publish/file_recorder.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/spsc_queue.hpp"

namespace sparsebody {

namespace {

constexpr std::size_t kQueueTicks = 512;

class FileRecorder final : public Publisher {
 public:
  FileRecorder(std::FILE* file, const FileRecorderOptions& o, std::unique_ptr<TickFormat> format)
      : file_(file), kind_(o.kind), path_(o.path), format_(std::move(format)), writer_([this] {
          write_loop();
        }) {}

  ~FileRecorder() override { (void)close(); }

  std::string_view kind() const override { return kind_; }
  const std::string& target() const override { return path_; }

  void publish(const TrackerTick& tick, const PublishContext& context) noexcept override {
    RecordedTick& r = staged_;
    r.t_ns = tick.devices.t_ns;
    r.index = tick.devices.index;
    r.stream = tick.stream;
    r.valid = tick.body.valid;
    r.frame.root_position = tick.body.world[0].position;
    r.frame.local_rotations = tick.body.local_rotations;
    r.world = tick.body.world;
    r.devices = tick.devices;
    r.skeleton = *context.skeleton;
    bool queued = queue_.push(r);
    while (!queued && context.offline &&
           !(context.stopping && context.stopping->load(std::memory_order_relaxed))) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      queued = queue_.push(r);
    }
    counts_.count(queued);
  }

  PublisherStats stats() const noexcept override { return counts_.stats(); }

  Status close() override {
    if (!file_) return status_;
    stop_.store(true, std::memory_order_release);
    if (writer_.joinable()) writer_.join();
    while (drain() > 0) {
    }
    if (written_ == 0) {  // nothing recorded (stopped at once, or a start that failed)
      std::fclose(file_);
      file_ = nullptr;
      std::remove(path_.c_str());
      return status_;
    }
    if (const std::string failed = format_->finish(file_, written_); !failed.empty())
      fail(failed.c_str());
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
    RecordedTick& r = popped_;
    text_.clear();
    std::size_t n = 0;
    while (n < kQueueTicks && queue_.pop(r)) {
      ++n;
      if (written_ == 0 && n == 1) format_->header(r, text_);
      format_->append(r, text_);
    }
    if (!text_.empty() && std::fwrite(text_.data(), 1, text_.size(), file_) != text_.size())
      fail("cannot write ticks");
    if (n > 0 && std::fflush(file_) != 0) fail("cannot write ticks");
    written_ += n;
    return n;
  }

  void fail(const char* what) {
    if (status_) status_ = Error{path_ + ": " + what + ": " + std::strerror(errno)};
  }

  std::FILE* file_;
  std::string_view kind_;
  std::string path_;
  std::unique_ptr<TickFormat> format_;
  SpscQueue<RecordedTick, kQueueTicks> queue_;
  RecordedTick staged_;  // the pipeline thread's
  RecordedTick popped_;  // the writer thread's
  std::string text_;
  std::uint64_t written_ = 0;
  Status status_ = Ok{};
  std::atomic<bool> stop_{false};
  TickCounts counts_;
  std::thread writer_;  // last: it starts once everything it uses is built
};

}  // namespace

Result<std::unique_ptr<Publisher>> create_file_recorder(const FileRecorderOptions& options,
                                                        std::unique_ptr<TickFormat> format) {
  FileRecorderOptions o = options;
  // "x" (C11): create, never open an existing file, so that no other recording is lost.
  std::FILE* f = std::fopen(o.path.c_str(), o.overwrite ? "w" : "wx");
  const std::filesystem::path wanted(options.path);
  for (int n = 2; !f && !o.overwrite && errno == EEXIST && n < 10000; ++n) {
    o.path = (wanted.parent_path() /
              (wanted.stem().string() + "-" + std::to_string(n) + wanted.extension().string()))
                 .string();
    f = std::fopen(o.path.c_str(), "wx");
  }
  if (!f)
    return Error{std::string(o.kind) + ": cannot create " + o.path + ": " + std::strerror(errno) +
                 "; check that its folder exists and is writable"};
  return std::unique_ptr<Publisher>(new FileRecorder(f, o, std::move(format)));
}

}  // namespace sparsebody
