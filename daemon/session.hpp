// One running configuration: the sources, the tracker and the publishers a DaemonConfig
// names, and the pipeline thread that moves samples through them. sparsebodyd runs one
// session at a time (a reload builds the next one before it stops this one) and
// `sparsebody replay --publish/--realtime` runs one from the command line.
//
// The pipeline thread: every millisecond it hands each source's due samples to the
// tracker, polls the ticks that are due and publishes each one to every publisher. Nothing
// on it allocates, blocks or logs; what other threads need (the status, a calibration's
// result) it leaves in a snapshot that they copy under a lock it only try-locks.
// A recording played as fast as possible goes through replay_offline instead (one source).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/result.hpp"
#include "daemon/config.hpp"
#include "daemon/latency_histogram.hpp"
#include "publish/publisher.hpp"
#include "tracker/body_tracker.hpp"

namespace sparsebody {

inline constexpr std::size_t kMaxSources = 8;

enum class CalibrationPhase { idle, standing, tpose, done, failed };
std::string_view to_string(CalibrationPhase p);

// How long a live calibration watches the user: standing, then in a T-pose.
struct CalibrationTiming {
  double standing_seconds = 4.0;
  double tpose_seconds = 4.0;
};

// When one tick's samples were in and its datagrams out (real time only).
struct TickTiming {
  std::uint64_t index = 0;  // TrackerTick::devices.index
  TimeNs ready_after_ns = 0;  // the earliest it can have become ready (session.cpp ready_after)
  TimeNs sent_ns = 0;         // every publisher had sent it
};

struct SessionSnapshot {
  TimeNs started_ns = 0;
  TimeNs updated_ns = 0;
  std::uint64_t ticks = 0;        // published
  std::uint64_t valid_ticks = 0;  // with every device tracked
  std::uint64_t silent_ticks = 0;  // not published: every device lost
  InputStats input;
  std::array<SourceHealth, kMaxSources> sources{};
  LatencyHistogram sample_to_send;  // the tick's last sample in to its last datagram sent (a bound)
  LatencyHistogram compute;         // the tracker's own time per tick
  bool calibrated = false;          // a measured skeleton is applied
  CalibrationPhase calibration = CalibrationPhase::idle;
  TimeNs calibration_phase_ends_ns = 0;
  std::uint64_t calibration_id = 0;  // counts completed calibrations (done or failed)
  double headset_height_m = 0.0;     // of the newest successful live calibration
  double controller_span_m = 0.0;
  bool span_measured = false;
  bool finished = false;             // every source has ended
  std::uint64_t heartbeat = 0;       // pipeline loop iterations
  bool realtime_priority = false;    // the pipeline thread runs SCHED_FIFO
};

class Session {
 public:
  // `skeleton`: the body's proportions until a calibration; unset, the stored calibration
  // (config.calibration_file) if there is one, else the standard skeleton.
  static Result<std::unique_ptr<Session>> create(const DaemonConfig& config,
                                                 std::optional<Skeleton> skeleton = {});
  // The same with sources the caller made (config.sources is not read).
  static Result<std::unique_ptr<Session>> create(const DaemonConfig& config,
                                                 std::vector<std::unique_ptr<DeviceSource>> sources,
                                                 std::optional<Skeleton> skeleton);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // One more publisher, after the config's (the web viewer's); an Error once started.
  Status add_publisher(std::unique_ptr<Publisher> publisher);
  void start();
  // Stops the pipeline thread and closes the publishers (a recorder completes its file).
  Status stop();
  // Starts a live calibration; its result is applied by the pipeline thread and handed to
  // take_calibration() for saving.
  void request_calibration(const CalibrationTiming& timing = {});
  std::optional<Result<Calibration>> take_calibration();

  void snapshot(SessionSnapshot& out) const;
  bool finished() const { return finished_.load(std::memory_order_acquire); }

  const DaemonConfig& config() const { return config_; }
  const std::vector<std::unique_ptr<DeviceSource>>& sources() const { return sources_; }
  const std::vector<std::unique_ptr<Publisher>>& publishers() const { return publishers_; }
  const BodyModel& model() const { return *tracker_.model(); }
  // The newest ticks' timings, oldest first; read after stop() (the benchmarks do).
  std::vector<TickTiming> recent_timings() const;
  double rate_hz() const { return tracker_.rate_hz(); }
  std::string calibration_source() const { return calibration_from_; }

 private:
  Session(DaemonConfig config, std::vector<std::unique_ptr<DeviceSource>> sources,
          BodyTracker tracker, std::vector<std::unique_ptr<Publisher>> publishers,
          bool calibrated, std::string calibration_from);
  void run_real_time();
  void run_offline();
  // ready_after: the earliest the tick can have become ready (0: offline).
  void on_tick(const TrackerTick& tick, TimeNs ready_after) noexcept;
  void step_calibration(TimeNs now) noexcept;
  void share(TimeNs now) noexcept;

  DaemonConfig config_;
  std::vector<std::unique_ptr<DeviceSource>> sources_;
  BodyTracker tracker_;
  std::vector<std::unique_ptr<Publisher>> publishers_;
  std::string calibration_from_;
  bool offline_;  // one recording played as fast as possible: run_offline

  // Pipeline thread's own.
  SessionSnapshot local_;
  PublishContext context_;
  std::uint64_t calibrations_requested_seen_ = 0;
  TimeNs tpose_ns_ = 0;
  std::array<TickTiming, 4096> timings_{};
  std::uint64_t timing_count_ = 0;

  mutable std::mutex shared_mutex_;  // guards shared_, calibration_result_, timing_
  SessionSnapshot shared_;
  std::optional<Result<Calibration>> calibration_result_;
  CalibrationTiming timing_;
  std::atomic<std::uint64_t> calibrations_requested_{0};

  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace sparsebody
