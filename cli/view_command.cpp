// `sparsebody view`: a BVH (through simulated devices, with its own motion beside the
// estimate) or a device log, run through a model, then played in the web viewer in real
// time, in a loop, until Ctrl-C. The body is computed first, as `replay` computes it, so
// the page shows exactly what `replay --out-bvh` writes.
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/replay_input.hpp"
#include "core/ip_address.hpp"
#include "mocap/resample.hpp"
#include "model/model_catalog.hpp"
#include "tracker/offline_replay.hpp"
#include "viewer/view_server.hpp"
#include "viewer/web_root.hpp"

namespace sparsebody::cli {
namespace {

struct ViewOptions {
  std::string bvh;
  std::string log;
  std::string model = "sparsebody";
  std::uint64_t seed = 1;
  BvhInputOptions input;
  std::string host = "127.0.0.1";
  std::uint16_t port = kDefaultFileViewerPort;
  std::string root;
  double speed = 1.0;
  bool once = false;
};

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

// What is played, and where the player is: read by the server's thread.
struct Playing {
  std::string file;
  std::string model;
  std::string skeleton_from;
  double rate_hz = 0;
  std::size_t ticks = 0;
  std::atomic<std::size_t> at{0};
  std::atomic<std::uint64_t> loops{0};
};

int run_view(const ViewOptions& o) {
  if (!(o.speed >= 0.05 && o.speed <= 20.0))
    return fail("view", Error{"--speed " + fmt::format("{}", o.speed) + ": give 0.05 to 20 (1: real time)"});
  // Browsers reach the page by address: the server refuses host names (docs/security.md).
  if (!is_ip_address(o.host))
    return fail("view", Error{"--host " + o.host + ": give an IP address (127.0.0.1: this machine only, "
                              "0.0.0.0: the LAN too)"});
  auto root = find_web_root(o.root);
  if (!root) return fail("view", root.error());
  auto in = open_replay_input(o.bvh, o.log, o.input, o.seed, Playback{});
  if (!in) return fail("view", in.error());
  auto model = load_model(o.model);
  if (!model) return fail("view", model.error());
  TrackerOptions options;
  options.skeleton = in.value().skeleton;
  options.align.policy = LatePolicy::wait;  // the offline rule
  auto tracker = BodyTracker::create(model.value(), options);
  if (!tracker) return fail("view", tracker.error());

  const std::optional<Motion>& truth = in.value().truth;
  std::vector<ViewTick> ticks;
  const auto replayed = replay_offline(tracker.value(), *in.value().source, [&](const TrackerTick& t) {
    ViewTick v;
    fill_view_tick(t, 0, v);
    if (truth) set_view_truth(motion_pose_at(*truth, t.devices.t_ns).world, v);
    ticks.push_back(v);
  });
  if (!replayed) return fail("view", replayed.error());
  if (ticks.empty()) return fail("view", Error{"no tick is covered by all three devices"});

  auto playing = std::make_shared<Playing>();
  playing->file = o.bvh.empty() ? o.log : o.bvh;
  playing->model = o.model;
  playing->skeleton_from = in.value().skeleton_from;
  playing->rate_hz = tracker.value().rate_hz();
  playing->ticks = ticks.size();

  ViewServerOptions server_options;
  server_options.host = o.host;
  server_options.port = o.port;
  server_options.root = root.value();
  ViewServerHooks hooks;
  const bool has_truth = truth.has_value();
  hooks.hello = [playing, has_truth] {
    ViewHello h;
    h.mode = "file";
    h.title = std::filesystem::path(playing->file).filename().string() + " by " + playing->model;
    h.rate_hz = playing->rate_hz;
    h.has_truth = has_truth;
    return h;
  };
  hooks.status = [playing] {
    const std::size_t at = playing->at.load();
    nlohmann::json j{{"file", playing->file}, {"model", playing->model},
                     {"skeleton_from", playing->skeleton_from}, {"rate_hz", playing->rate_hz},
                     {"tick", at}, {"ticks", playing->ticks}, {"loops", playing->loops.load()}};
    std::string text = fmt::format(
        "sparsebody view: {}\nmodel:       {} ({:.0f} Hz), skeleton from {}\nplaying:     tick {} of {} "
        "({:.1f} s of {:.1f} s), loop {}\n",
        playing->file, playing->model, playing->rate_hz, playing->skeleton_from, at + 1, playing->ticks,
        static_cast<double>(at) / playing->rate_hz, static_cast<double>(playing->ticks) / playing->rate_hz,
        playing->loops.load() + 1);
    return std::pair{std::move(j), std::move(text)};
  };
  auto feed = std::make_shared<ViewFeed>();
  auto server = ViewServer::start(server_options, feed, std::move(hooks));
  if (!server) return fail("view", server.error());

  std::cout << "sparsebody view: " << playing->file << ": " << ticks.size() << " ticks at "
            << playing->rate_hz << " Hz by " << o.model << ", skeleton from " << playing->skeleton_from
            << (has_truth ? "; the source motion is drawn beside the estimate" : "") << "\n"
            << "open " << server.value()->url() << " in a browser (the page: " << root.value().string()
            << "; Ctrl-C stops)" << std::endl;

  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / (playing->rate_hz * o.speed)));
  auto next = std::chrono::steady_clock::now();
  while (!g_stop.load()) {
    for (std::size_t i = 0; i < ticks.size() && !g_stop.load(); ++i) {
      playing->at.store(i);
      feed->push(ticks[i]);
      next += period;
      std::this_thread::sleep_until(next);
    }
    if (o.once) break;
    playing->loops.fetch_add(1);
  }
  const ViewServerStats st = server.value()->stats();
  server.value()->stop();
  std::cout << "sparsebody view: " << st.browsers_seen << " browsers watched, " << st.ticks_sent
            << " ticks sent, " << st.ticks_dropped << " dropped for slow browsers\n";
  return g_stop.load() ? 130 : 0;
}

}  // namespace

void register_view(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Play a BVH (through simulated devices, its own motion drawn beside the estimate) "
              "or a device log through a model in the web viewer, in real time, in a loop");
  cmd->add_option("--bvh", o->bvh, "Source motion: simulated devices with default noise");
  cmd->add_option("--log", o->log, "Device log (CSV); the skeleton comes from calibrating on it");
  cmd->add_option("--model", o->model, "Model name or weight file")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Simulator seed (with --bvh)")->capture_default_str();
  cmd->add_option("--host", o->host, "Address to serve the page on (0.0.0.0: the LAN too)")->capture_default_str();
  cmd->add_option("--port", o->port, "Port to serve the page on (0: any free one)")->capture_default_str();
  cmd->add_option("--root", o->root, "The page's folder (default: found, as the daemon finds it)");
  cmd->add_option("--speed", o->speed, "Playback speed, 1 = real time")->capture_default_str();
  cmd->add_flag("--once", o->once, "Play once, then stop (default: loop until Ctrl-C)");
  o->input.add_to(*cmd);
  cmd->callback([o, &status] { status.code = run_view(*o); });
}

}  // namespace sparsebody::cli
