#include "daemon/service.hpp"

#include <signal.h>
#include <systemd/sd-daemon.h>

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>

#include "daemon/logging.hpp"
#include "daemon/paths.hpp"
#include "daemon/publisher_monitor.hpp"
#include "daemon/session.hpp"
#include "daemon/status_json.hpp"
#include "daemon/status_server.hpp"
#include "viewer/view_publisher.hpp"
#include "viewer/view_server.hpp"
#include "viewer/web_root.hpp"

namespace sparsebody {

namespace {

constexpr long kWaitNs = 100'000'000;  // the control loop's period
constexpr TimeNs kStatusLineNs = 5 * kNsPerSecond;

sigset_t handled_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGHUP);
  return s;
}

void log_lines(spdlog::level::level_enum level, const std::string& prefix, const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    spdlog::log(level, "{}{}", prefix, text.substr(start, end - start));
    start = end + 1;
  }
}

void log_session(const Session& s) {
  spdlog::info("model {} ({} Hz, {}), body from {}", s.config().model, s.rate_hz(),
               to_string(s.model().info().kind), s.calibration_source());
  for (const auto& src : s.sources())
    spdlog::info("source {}: {}", src->info().kind, src->info().name);
  for (const auto& p : s.publishers()) spdlog::info("publishing {} to {}", p->kind(), p->target());
}

class Service {
 public:
  explicit Service(std::string file) : file_(std::move(file)) {}

  int run() {
    auto config = load_daemon_config(file_);
    if (!config) {
      log_lines(spdlog::level::err, "", config.error().message);
      return 2;
    }
    if (Status s = set_up_logging(config.value().log_level); !s) spdlog::error("{}", s.error().message);
    start_viewer(config.value().viewer);
    auto session = make_session(config.value());
    if (!session) {
      log_lines(spdlog::level::err, "", session.error().message);
      return 1;
    }
    install(std::move(session.value()));
    auto server = StatusServer::start(status_socket_path(config.value()),
                                      [this](std::string_view r) { return handle(r); });
    if (!server) {
      spdlog::error("{}", server.error().message);
      (void)current()->stop();
      return 1;
    }
    status_server_ = std::move(server.value());
    spdlog::info("status on {} (sparsebody status)", status_server_->path());
    sd_notify(0, "READY=1");
    return loop();
  }

  // The web viewer lives across reloads (a browser keeps its page); one that cannot start
  // is logged and the daemon runs without it.
  void start_viewer(const ViewerConfig& v) {
    viewer_config_ = v;
    if (!v.enabled) {
      spdlog::info("web viewer off ([viewer] enabled = false)");
      return;
    }
    auto root = find_web_root(v.root);
    if (!root) return viewer_failed(root.error().message);
    ViewServerOptions options;
    options.host = v.host;
    options.port = v.port;
    options.root = root.value();
    ViewServerHooks hooks;
    hooks.hello = [this] { return viewer_hello(); };
    hooks.status = [this] {
      nlohmann::json j = status_now();
      return std::pair{j, j.is_null() ? std::string("sparsebodyd is starting\n") : format_status(j)};
    };
    hooks.calibrate = [this] {
      const nlohmann::json reply = start_calibration({});
      if (reply.contains("error")) return std::pair{false, reply.value("error", std::string())};
      return std::pair{true, fmt::format("stand still for {:.0f} s, then hold a T-pose for {:.0f} s",
                                         reply.value("standing_s", 0.0), reply.value("tpose_s", 0.0))};
    };
    auto server = ViewServer::start(options, view_feed_, std::move(hooks));
    if (!server) return viewer_failed(server.error().message);
    viewer_ = std::move(server.value());
    spdlog::info("web viewer on {} (open it in a browser on this machine; the page: {})", viewer_->url(),
                 root.value().string());
  }

  void viewer_failed(const std::string& why) {
    viewer_error_ = why;
    spdlog::error("web viewer off: {}", why);
  }

  ViewHello viewer_hello() {
    ViewHello h;
    h.mode = "daemon";
    h.can_calibrate = true;
    if (const auto session = current()) {
      h.title = "sparsebodyd, model " + session->config().model;
      h.rate_hz = session->rate_hz();
    } else {
      h.title = "sparsebodyd (starting)";
    }
    return h;
  }

  nlohmann::json viewer_json() {
    nlohmann::json v{{"enabled", viewer_ != nullptr}};
    if (!viewer_) {
      if (!viewer_error_.empty()) v["error"] = viewer_error_;
      return v;
    }
    const ViewServerStats st = viewer_->stats();
    v["url"] = viewer_->url();
    v["browsers"] = st.browsers;
    v["browsers_seen"] = st.browsers_seen;
    v["requests"] = st.http_requests;
    v["refused"] = st.refused;
    v["ticks_sent"] = st.ticks_sent;
    v["ticks_dropped"] = st.ticks_dropped;
    v["stalled"] = st.stalled;
    v["feed_dropped"] = view_feed_->dropped();
    return v;
  }

  // A session from `config`, publishing to the viewer too when it runs.
  Result<std::unique_ptr<Session>> make_session(const DaemonConfig& config) {
    auto session = Session::create(config);
    if (session && viewer_)
      if (Status added = session.value()->add_publisher(create_view_publisher(view_feed_, viewer_->url())); !added)
        return added.error();
    return session;
  }

 private:
  std::shared_ptr<Session> current() {
    std::lock_guard lock(mutex_);
    return session_;
  }

  void install(std::unique_ptr<Session> next) {
    next->start();
    log_session(*next);
    monitor_.watch(next->publishers());
    std::lock_guard lock(mutex_);
    session_ = std::move(next);
  }

  // The status as `sparsebody status --json` prints it; null before the first session.
  nlohmann::json status_now() {
    const auto session = current();
    if (!session) return nullptr;
    SessionSnapshot& s = *status_snapshot_;
    std::lock_guard lock(status_mutex_);
    session->snapshot(s);
    nlohmann::json j = status_json(*session, s, calibration_outcome());
    j["viewer"] = viewer_json();
    return j;
  }

  nlohmann::json start_calibration(const CalibrationTiming& timing) {
    const auto session = current();
    if (!session) return {{"error", "sparsebodyd is starting; try again in a moment"}};
    // The running session is about to stop: a calibration started on it would be lost.
    if (reloading_.load()) return {{"error", "sparsebodyd is reloading its config; try again in a moment"}};
    set_calibration_outcome("", "");
    session->request_calibration(timing);
    spdlog::info("live calibration: stand still for {:.0f} s, then hold a T-pose for {:.0f} s",
                 timing.standing_seconds, timing.tpose_seconds);
    return {{"calibration", "started"}, {"standing_s", timing.standing_seconds}, {"tpose_s", timing.tpose_seconds}};
  }

  std::string handle(std::string_view request) {
    if (request == "status") return status_now().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (request.rfind("calibrate", 0) == 0) {
      CalibrationTiming timing;
      if (request.size() > 9) {
        // "calibrate STANDING_S TPOSE_S"
        double standing = 0, tpose = 0;
        char extra = 0;
        const std::string args(request.substr(9));
        if (std::sscanf(args.c_str(), "%lf %lf %c", &standing, &tpose, &extra) != 2 ||
            !(standing >= 0.5 && standing <= 30.0 && tpose >= 0.5 && tpose <= 30.0))
          return nlohmann::json{{"error", "give 'calibrate' or 'calibrate STANDING_S TPOSE_S', "
                                          "each 0.5 to 30 seconds"}}
              .dump();
        timing = {standing, tpose};
      }
      return start_calibration(timing).dump();
    }
    return nlohmann::json{{"error", "unknown request; send 'status' or 'calibrate'"}}.dump();
  }

  void reload() {
    sd_notifyf(0, "RELOADING=1\nMONOTONIC_USEC=%lld",
               static_cast<long long>(monotonic_now() / 1000));
    spdlog::info("reloading {}", file_);
    reloading_.store(true);
    struct Reloaded {  // cleared however reload() leaves
      std::atomic<bool>& flag;
      ~Reloaded() { flag.store(false); }
    } reloaded{reloading_};
    auto config = load_daemon_config(file_);
    if (!config) {
      log_lines(spdlog::level::err, "reload failed, keeping the running config: ",
                config.error().message);
    } else if (auto next = make_session(config.value()); !next) {
      log_lines(spdlog::level::err, "reload failed, keeping the running config: ",
                next.error().message);
    } else {
      const auto old = current();
      if (Status st = old->stop(); !st) spdlog::warn("{}", st.error().message);
      (void)set_up_logging(config.value().log_level);
      if (status_socket_path(config.value()) != status_server_->path())
        spdlog::warn("status_socket changes take effect at the next start; still on {}",
                     status_server_->path());
      if (config.value().viewer != viewer_config_)
        spdlog::warn("[viewer] changes take effect at the next start; the viewer stays as it was");
      install(std::move(next.value()));
      spdlog::info("reloaded {}", file_);
    }
    sd_notify(0, "READY=1");
  }

  CalibrationOutcome calibration_outcome() {
    std::lock_guard lock(message_mutex_);
    return calibration_outcome_;
  }
  void set_calibration_outcome(std::string result, std::string message) {
    std::lock_guard lock(message_mutex_);
    calibration_outcome_ = {std::move(result), std::move(message)};
  }

  void save_calibration_result(Session& session) {
    auto result = session.take_calibration();
    if (!result) return;
    if (!result->ok()) {
      spdlog::warn("live calibration failed: {}; the previous skeleton stays",
                   result->error().message);
      set_calibration_outcome("failed", result->error().message);
      return;
    }
    const Calibration& c = result->value();
    const std::string path = calibration_path(session.config());
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    if (Status s = save_calibration(path, c); !s) {
      spdlog::error("live calibration applied but not saved: {}", s.error().message);
      set_calibration_outcome("not_saved", s.error().message);
      return;
    }
    set_calibration_outcome("applied", "saved to " + path);
    spdlog::info("live calibration applied and saved to {}: headset {:.3f} m, span {:.3f} m{}",
                   path, c.headset_height_m, c.controller_span_m,
                   c.span_measured ? "" : " (no T-pose seen: span from height)");
  }

  int loop() {
    const sigset_t signals = handled_signals();
    std::uint64_t usec = 0;
    const bool watchdog = sd_watchdog_enabled(0, &usec) > 0;
    std::uint64_t last_heartbeat = 0;
    TimeNs last_status = 0;
    for (;;) {
      const timespec wait{0, kWaitNs};
      const int sig = sigtimedwait(&signals, nullptr, &wait);
      if (sig == SIGTERM || sig == SIGINT) {
        sd_notify(0, "STOPPING=1");
        spdlog::info("stopping ({})", sig == SIGTERM ? "SIGTERM" : "SIGINT");
        return finish();
      }
      if (sig == SIGHUP) reload();
      const auto session = current();
      const TimeNs now = monotonic_now();
      monitor_.check(now);
      save_calibration_result(*session);
      session->snapshot(*control_snapshot_);
      const SessionSnapshot& s = *control_snapshot_;
      if (watchdog && (s.heartbeat != last_heartbeat || s.finished)) sd_notify(0, "WATCHDOG=1");
      last_heartbeat = s.heartbeat;
      if (now - last_status >= kStatusLineNs) {
        sd_notifyf(0, "STATUS=%llu ticks, sample to datagram p99 %.2f ms",
                   static_cast<unsigned long long>(s.ticks), s.sample_to_send.percentile_ms(0.99));
        last_status = now;
      }
      if (session->finished()) {
        spdlog::info("every source has ended after {} ticks", s.ticks);
        return finish();
      }
    }
  }

  int finish() {
    const auto session = current();
    const Status st = session->stop();
    if (!st) spdlog::error("{}", st.error().message);
    status_server_.reset();
    if (viewer_) viewer_->stop();
    return st ? 0 : 1;
  }

  std::string file_;
  std::atomic<bool> reloading_{false};  // from reading the new config to installing its session
  std::mutex mutex_;  // guards session_
  std::shared_ptr<Session> session_;
  std::unique_ptr<StatusServer> status_server_;
  PublisherMonitor monitor_;
  std::mutex message_mutex_;  // guards calibration_outcome_
  CalibrationOutcome calibration_outcome_;
  std::mutex status_mutex_;  // the status thread's snapshot
  std::unique_ptr<SessionSnapshot> status_snapshot_ = std::make_unique<SessionSnapshot>();
  std::unique_ptr<SessionSnapshot> control_snapshot_ = std::make_unique<SessionSnapshot>();
  // Last: the viewer's thread calls into the members above until viewer_ is destroyed.
  ViewerConfig viewer_config_;
  std::string viewer_error_;
  std::shared_ptr<ViewFeed> view_feed_ = std::make_shared<ViewFeed>();
  std::unique_ptr<ViewServer> viewer_;
};

}  // namespace

int run_service(const std::string& config_file) {
  // Signals are taken by the control loop (sigtimedwait), so every thread started from
  // here on blocks them.
  const sigset_t signals = handled_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  (void)set_up_logging("info");
  return Service(config_file).run();
}

}  // namespace sparsebody
