#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "cli/command.hpp"
#include "daemon/paths.hpp"
#include "daemon/status_server.hpp"
#include "drivers/device_log/device_log_source.hpp"
#include "tracker/offline_replay.hpp"

#include <nlohmann/json.hpp>

namespace sparsebody::cli {
namespace {

struct CalibrateOptions {
  std::string log;
  std::string out;
  bool live = false;
  std::string socket;
  double standing_seconds = 4.0;
  double tpose_seconds = 4.0;
};

int run_offline(const CalibrateOptions& o) {
  auto source = create_device_log_source(o.log, Playback{});
  if (!source) return fail("calibrate", source.error());
  auto c = calibrate_offline(*source.value(), kModelRateHz);
  if (!c) return fail("calibrate", Error{o.log + ": " + c.error().message});
  const Status st = save_calibration(o.out, c.value());
  if (!st) return fail("calibrate", st.error());
  std::cout << "sparsebody calibrate: standing headset height " << c.value().headset_height_m
            << " m, controller span " << c.value().controller_span_m << " m ("
            << (c.value().span_measured ? std::to_string(c.value().tpose_ticks) + " T-pose ticks"
                                        : std::string("no T-pose seen: derived from height"))
            << ") -> " << o.out << "\n";
  return 0;
}

Result<nlohmann::json> ask(const std::string& path, std::string_view request) {
  auto reply = query_status(path, request);
  if (!reply) return reply.error();
  auto j = nlohmann::json::parse(reply.value(), nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return Error{"sparsebodyd at " + path + " sent an unexpected reply"};
  if (j.contains("error")) return Error{"sparsebodyd: " + j["error"].get<std::string>()};
  return j;
}

// Asks the running daemon to calibrate and walks the user through it.
int run_live(const CalibrateOptions& o) {
  const std::string path = o.socket.empty() ? find_status_socket() : o.socket;
  auto before = ask(path, "status");
  if (!before) return fail("calibrate", before.error());
  const auto completed = before.value()["calibration"].value("completed", 0);
  auto started = ask(path, "calibrate " + std::to_string(o.standing_seconds) + " " +
                               std::to_string(o.tpose_seconds));
  if (!started) return fail("calibrate", started.error());
  std::string phase;
  // However the daemon fares (a reload mid-way starts its count again), this ends.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(o.standing_seconds + o.tpose_seconds + 10.0);
  for (;;) {
    if (std::chrono::steady_clock::now() > deadline)
      return fail("calibrate", Error{"the daemon did not finish the calibration in time; see its "
                                     "log (journalctl -u sparsebodyd)"});
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    auto now = ask(path, "status");
    if (!now) return fail("calibrate", now.error());
    const auto& c = now.value()["calibration"];
    const std::string p = c.value("phase", "");
    if (p != phase) {
      phase = p;
      if (p == "standing")
        std::cout << "Stand upright and still, looking ahead (" << c.value("phase_left_s", 0.0)
                  << " s)" << std::endl;
      else if (p == "tpose")
        std::cout << "Now hold a T-pose: arms straight out to the sides, controllers level ("
                  << c.value("phase_left_s", 0.0) << " s)" << std::endl;
    }
    if (c.value("completed", 0) > completed) {
      const std::string result = c.value("result", "");
      const std::string message = c.value("message", "");
      if (result.empty()) continue;  // the daemon is still saving it
      if (result == "failed")
        return fail("calibrate", Error{"the daemon could not calibrate: " + message});
      std::cout << "sparsebody calibrate: headset height " << c.value("headset_height_m", 0.0)
                << " m, controller span " << c.value("controller_span_m", 0.0) << " m"
                << (c.value("span_measured", false) ? "" : " (no T-pose seen: derived from height)")
                << "; " << (result == "applied" ? "applied and " : "applied but not saved: ") << message << "\n";
      return result == "applied" ? 0 : 1;
    }
    if (now.value().value("finished", false))
      return fail("calibrate", Error{"the daemon's sources ended before the calibration did"});
  }
}

int run_calibrate(const CalibrateOptions& o) {
  if (o.live) {
    if (!o.log.empty() || !o.out.empty())
      return fail("calibrate", Error{"--live measures the running daemon's user; drop --log and --out"});
    return run_live(o);
  }
  if (o.log.empty() || o.out.empty())
    return fail("calibrate", Error{"give --log and --out (or --live, with sparsebodyd running)"});
  return run_offline(o);
}

}  // namespace

void register_calibrate(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Measure height and arm span from a device log, or live through the running "
                   "sparsebodyd; save the scaled skeleton");
  cmd->add_option("--log", o->log, "Device log: stand upright, and hold a T-pose for a second");
  cmd->add_option("--out", o->out, "Calibration file to write (TOML)");
  cmd->add_flag("--live", o->live,
                "Calibrate the running daemon's user: a few seconds standing, then a T-pose; "
                "the daemon saves and applies it");
  cmd->add_option("--socket", o->socket, "With --live: the daemon's status socket");
  cmd->add_option("--standing-seconds", o->standing_seconds, "With --live: how long to stand still")
      ->check(finite_range(0.5, 30.0))->capture_default_str();
  cmd->add_option("--tpose-seconds", o->tpose_seconds, "With --live: how long to hold the T-pose")
      ->check(finite_range(0.5, 30.0))->capture_default_str();
  cmd->callback([o, &status] { status.code = run_calibrate(*o); });
}

}  // namespace sparsebody::cli
