#include "daemon/session.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "daemon/paths.hpp"
#include "daemon/device_sources.hpp"
#include "model/model_catalog.hpp"
#include "publish/bvh_recorder.hpp"
#include "publish/tick_recorders.hpp"
#include "publish/osc_publisher.hpp"
#include "publish/vmc_publisher.hpp"
#include "publish/vrchat_publisher.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody {

namespace {

// How often the pipeline thread looks at its sources: the most a due sample waits. Half a
// millisecond costs about 1 % of a core in wake-ups.
constexpr TimeNs kPollPeriodNs = 500'000;
// SCHED_FIFO priority of the pipeline thread: above ordinary threads, well below the
// kernel's own (50) and below what audio servers take.
constexpr int kRealTimePriority = 10;
// Loop rounds between copies of the snapshot for other threads (10 ms).
constexpr std::uint64_t kShareEvery = 20;

// "FILE:LINE: KEY: ", or "FILE: KEY: " for a default (no line in the file).
std::string where(const std::string& file, int line, std::string_view what) {
  return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
         std::string(what) + ": ";
}

// The earliest a tick can have become ready, so that timing from it bounds the latency from
// above. It was not ready at the previous round's poll. Waiting, it became ready when the
// last sample it needed arrived: one of those handed over this round (samples carry the
// monotonic time they arrived at), so no earlier than the oldest of them. Extrapolating, no
// earlier than its own instant. A tick sent because a device was declared lost: only the
// previous round is known.
TimeNs ready_after(const TrackerTick& tick, LatePolicy policy, TimeNs earliest_this_round,
                   TimeNs previous_round) {
  if (!tick.devices.valid()) return previous_round;
  if (policy == LatePolicy::extrapolate) return std::max(tick.devices.t_ns, previous_round);
  return std::max(earliest_this_round, previous_round);
}

Result<std::unique_ptr<Publisher>> make_publisher(const PublisherConfig& p, double rate_hz) {
  switch (p.kind) {
    case PublisherConfig::Kind::vmc:
      return create_vmc_publisher({p.host, p.port, p.max_datagram_bytes, p.optional_bones});
    case PublisherConfig::Kind::osc:
      return create_osc_publisher({p.host, p.port, p.max_datagram_bytes});
    case PublisherConfig::Kind::vrchat:
      return create_vrchat_publisher({p.host, p.port, p.trackers, p.head_position, p.head_rotation});
    case PublisherConfig::Kind::bvh:
      return create_bvh_recorder({p.path, p.overwrite, p.unit, rate_hz});
    case PublisherConfig::Kind::json:
      return create_json_lines_recorder({p.path, p.overwrite});
    case PublisherConfig::Kind::csv:
      return create_csv_recorder({p.path, p.overwrite});
  }
  return Error{"unknown publisher kind"};
}

}  // namespace

std::string_view to_string(CalibrationPhase p) {
  switch (p) {
    case CalibrationPhase::idle: return "idle";
    case CalibrationPhase::standing: return "standing";
    case CalibrationPhase::tpose: return "tpose";
    case CalibrationPhase::done: return "done";
    case CalibrationPhase::failed: return "failed";
  }
  return "?";
}

Result<std::unique_ptr<Session>> Session::create(const DaemonConfig& config,
                                                 std::optional<Skeleton> skeleton) {
  std::vector<std::unique_ptr<DeviceSource>> sources;
  for (const SourceConfig& s : config.sources) {
    auto source = make_source(s);
    if (!source) return Error{where(config.file, s.line, "source") + source.error().message};
    sources.push_back(std::move(source.value()));
  }
  return create(config, std::move(sources), std::move(skeleton));
}

Result<std::unique_ptr<Session>> Session::create(const DaemonConfig& config,
                                                 std::vector<std::unique_ptr<DeviceSource>> sources,
                                                 std::optional<Skeleton> skeleton) {
  auto model = load_model(config.model);
  if (!model) return Error{where(config.file, config.model_line, "model.name") + model.error().message};
  if (model.value()->info().velocity_source != VelocitySource::world)
    return Error{where(config.file, config.model_line, "model.name") + config.model + " was trained on normalised "
                 "velocities (a model-card ablation), which live input cannot give; use a "
                 "shipped model"};

  std::array<bool, kDeviceCount> roles{};
  bool offline = false;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const DeviceSource& source = *sources[i];
    const std::string at = i < config.sources.size()
                               ? where(config.file, config.sources[i].line, "source")
                               : source.info().name + ": ";
    for (std::size_t r = 0; r < kDeviceCount; ++r) {
      if (!source.info().roles[r]) continue;
      if (roles[r])
        return Error{at + "a second source for the " + std::string(kDeviceNames[r]) +
                     "; give each device role one source"};
      roles[r] = true;
    }
    offline = offline || source.replays_to_end();
  }
  if (sources.empty()) return Error{config.file + ": no source; add a [[source]]"};
  if (sources.size() > kMaxSources)
    return Error{config.file + ": at most " + std::to_string(kMaxSources) + " sources"};
  if (offline && sources.size() != 1)
    return Error{config.file + ": a source played as fast as possible must be the only source; "
                 "play several in real time"};
  for (std::size_t r = 0; r < kDeviceCount; ++r)
    if (!roles[r])
      return Error{config.file + ": no source reports the " + std::string(kDeviceNames[r]) +
                   "; the body needs the headset and both controllers"};

  bool calibrated = false;
  std::string calibration_from = "the standard skeleton";
  TrackerOptions options;
  options.embedding_cadence = config.embedding_cadence;
  options.align.policy = config.late_policy;
  options.align.max_extrapolation_ns = static_cast<TimeNs>(config.max_extrapolation_ms * 1e6);
  // replay_offline is the offline rule: it waits for every device by definition.
  if (offline) options.align.policy = LatePolicy::wait;
  if (skeleton) {
    options.skeleton = *skeleton;
    calibration_from = "the source's skeleton";
  } else {
    const std::string path = calibration_path(config);
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
      auto c = load_calibration(path);
      if (!c)
        return Error{c.error().message + " (calibrate again, or delete the file to use the "
                     "standard skeleton)"};
      options.skeleton = c.value().skeleton;
      calibrated = true;
      calibration_from = path;
    }
  }
  auto tracker = BodyTracker::create(model.value(), options);
  if (!tracker) return Error{config.file + ": " + tracker.error().message};

  // Recorders last: a network publisher that cannot start must not leave a new, empty
  // recording behind.
  std::vector<std::unique_ptr<Publisher>> publishers;
  for (const bool recorders : {false, true})
    for (const PublisherConfig& p : config.publishers) {
      if (records_to_file(p.kind) != recorders) continue;
      auto publisher = make_publisher(p, tracker.value().rate_hz());
      if (!publisher) return Error{where(config.file, p.line, "publish") + publisher.error().message};
      publishers.push_back(std::move(publisher.value()));
    }
  return std::unique_ptr<Session>(new Session(config, std::move(sources), std::move(tracker.value()),
                                              std::move(publishers), calibrated,
                                              std::move(calibration_from)));
}

Session::Session(DaemonConfig config, std::vector<std::unique_ptr<DeviceSource>> sources,
                 BodyTracker tracker, std::vector<std::unique_ptr<Publisher>> publishers,
                 bool calibrated, std::string calibration_from)
    : config_(std::move(config)),
      sources_(std::move(sources)),
      tracker_(std::move(tracker)),
      publishers_(std::move(publishers)),
      calibration_from_(std::move(calibration_from)),
      offline_(sources_.size() == 1 && sources_[0]->replays_to_end()) {
  local_.calibrated = calibrated;
  shared_ = local_;
}

Session::~Session() { (void)stop(); }

Status Session::add_publisher(std::unique_ptr<Publisher> publisher) {
  // The pipeline thread reads the list without a lock.
  if (thread_.joinable()) return Error{"a publisher cannot be added to a running session"};
  publishers_.push_back(std::move(publisher));
  return Ok{};
}

void Session::start() {
  if (thread_.joinable()) return;
  local_.started_ns = monotonic_now();
  // VMC's /VMC/Ext/T counts from the daemon's first session: a reload does not restart it.
  static const TimeNs first_start = local_.started_ns;
  context_.started_ns = first_start;
  context_.calibrated = local_.calibrated;
  context_.skeleton = &tracker_.skeleton();
  const bool offline = offline_;
  context_.offline = offline;
  context_.stopping = &stop_;
  thread_ = std::thread([this, offline] {
    pthread_setname_np(pthread_self(), "sb-pipeline");
    if (!offline) {
      // A real-time thread is woken on time even when the machine is busy; without the
      // right (root, CAP_SYS_NICE, or RLIMIT_RTPRIO as the unit's LimitRTPRIO= gives) it
      // stays a normal thread, and the status says so.
      const sched_param param{kRealTimePriority};
      local_.realtime_priority = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
    }
    offline ? run_offline() : run_real_time();
  });
}

Status Session::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  Status result = Ok{};
  for (auto& p : publishers_) {
    Status s = p->close();
    if (!s && result) result = s;
  }
  return result;
}

void Session::run_real_time() {
  TimeNs next = monotonic_now();
  TimeNs previous = next;
  const LatePolicy policy = tracker_.align_config().policy;
  TrackerTick tick;
  while (!stop_.load(std::memory_order_acquire)) {
    const TimeNs now = monotonic_now();
    bool all_finished = true;
    // The oldest sample handed over this round: a tick that becomes ready now was waiting
    // for one of them (or for a device to be declared lost, since the previous round).
    TimeNs earliest = now;
    for (auto& source : sources_) {
      // A source with more than a ring's worth due is drained over several polls.
      while (tracker_.push_from(*source, now, &earliest) == Aligner::kRingCapacity)
        while (tracker_.poll(now, tick)) on_tick(tick, ready_after(tick, policy, earliest, previous));
      all_finished = all_finished && source->finished();
    }
    while (tracker_.poll(now, tick)) on_tick(tick, ready_after(tick, policy, earliest, previous));
    step_calibration(now);
    ++local_.heartbeat;
    if (all_finished) {
      local_.finished = true;
      share(now);
      break;
    }
    if (local_.heartbeat % kShareEvery == 0) share(now);
    previous = now;
    next += kPollPeriodNs;
    if (next < now) next = now;  // after a stall, do not try to catch up with a burst
    std::this_thread::sleep_for(std::chrono::nanoseconds(next - monotonic_now()));
  }
  finished_.store(local_.finished, std::memory_order_release);
}

void Session::run_offline() {
  // replay_offline polls at recording time; the calibration clock runs on it too.
  const auto replayed = replay_offline(
      tracker_, *sources_[0],
      [this](const TrackerTick& tick) {
        on_tick(tick, 0);
        step_calibration(tick.devices.t_ns);
        ++local_.heartbeat;
        if (local_.ticks % 64 == 0) share(monotonic_now());
      },
      &stop_);
  (void)replayed;  // Session::create refuses what replay_offline would refuse
  local_.finished = !stop_.load(std::memory_order_acquire);
  share(monotonic_now());
  finished_.store(local_.finished, std::memory_order_release);
}

void Session::on_tick(const TrackerTick& tick, TimeNs ready_after) noexcept {
  if (!tick.has_body) return;
  // Every device silent (a bridge that stopped, all unplugged): the body is not sent
  // frozen in its last pose; receivers see it stop, and it comes back with the devices.
  const bool all_lost = std::all_of(tick.devices.state.begin(), tick.devices.state.end(),
                                    [](DeviceState s) { return s == DeviceState::lost; });
  if (all_lost) {
    ++local_.silent_ticks;
    return;
  }
  context_.calibrated = local_.calibrated;
  context_.ready_after_ns = ready_after;
  for (auto& p : publishers_) p->publish(tick, context_);
  const TimeNs sent = monotonic_now();
  ++local_.ticks;
  local_.valid_ticks += tick.body.valid;
  local_.compute.add(tick.compute_ns);
  // Real time only (see ready_after above).
  if (ready_after > 0) {
    local_.sample_to_send.add(sent - ready_after);
    timings_[timing_count_ % timings_.size()] = {tick.devices.index, ready_after, sent};
    ++timing_count_;
  }
}

std::vector<TickTiming> Session::recent_timings() const {
  std::vector<TickTiming> out;
  const std::uint64_t n = std::min<std::uint64_t>(timing_count_, timings_.size());
  for (std::uint64_t k = timing_count_ - n; k < timing_count_; ++k)
    out.push_back(timings_[k % timings_.size()]);
  return out;
}

void Session::request_calibration(const CalibrationTiming& timing) {
  {
    std::lock_guard lock(shared_mutex_);
    timing_ = timing;
  }
  calibrations_requested_.fetch_add(1, std::memory_order_release);
}

void Session::step_calibration(TimeNs now) noexcept {
  const std::uint64_t requested = calibrations_requested_.load(std::memory_order_acquire);
  if (requested != calibrations_requested_seen_) {
    CalibrationTiming timing;
    if (!shared_mutex_.try_lock()) return;  // next time round
    timing = timing_;
    shared_mutex_.unlock();
    calibrations_requested_seen_ = requested;
    tracker_.restart_calibration();
    local_.calibration = CalibrationPhase::standing;
    local_.calibration_phase_ends_ns = now + seconds_to_ns(timing.standing_seconds);
    tpose_ns_ = seconds_to_ns(timing.tpose_seconds);
    return;
  }
  if (local_.calibration == CalibrationPhase::standing && now >= local_.calibration_phase_ends_ns) {
    local_.calibration = CalibrationPhase::tpose;
    local_.calibration_phase_ends_ns = now + tpose_ns_;
  } else if (local_.calibration == CalibrationPhase::tpose && now >= local_.calibration_phase_ends_ns) {
    if (!shared_mutex_.try_lock()) return;  // next time round
    // A rare event, not a tick: the result (and an error's message) may allocate.
    Result<Calibration> c = tracker_.calibrate();
    local_.calibration = c ? CalibrationPhase::done : CalibrationPhase::failed;
    if (c) {
      local_.calibrated = true;
      local_.headset_height_m = c.value().headset_height_m;
      local_.controller_span_m = c.value().controller_span_m;
      local_.span_measured = c.value().span_measured;
    }
    ++local_.calibration_id;
    calibration_result_ = std::move(c);
    shared_mutex_.unlock();
  }
}

std::optional<Result<Calibration>> Session::take_calibration() {
  std::lock_guard lock(shared_mutex_);
  auto r = std::move(calibration_result_);
  calibration_result_.reset();
  return r;
}

void Session::share(TimeNs now) noexcept {
  local_.updated_ns = now;
  local_.input = tracker_.stats();
  for (std::size_t i = 0; i < sources_.size() && i < kMaxSources; ++i)
    local_.sources[i] = sources_[i]->health();
  if (!shared_mutex_.try_lock()) return;  // a reader is copying: the next share will do
  shared_ = local_;
  shared_mutex_.unlock();
}

void Session::snapshot(SessionSnapshot& out) const {
  std::lock_guard lock(shared_mutex_);
  out = shared_;
}

}  // namespace sparsebody
