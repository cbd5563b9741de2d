#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>
#include <utility>

#include "cli/command.hpp"
#include "cli/replay_input.hpp"
#include "daemon/session.hpp"
#include "model/model_catalog.hpp"

namespace sparsebody::cli {
namespace {

struct ReplayOptions {
  std::string bvh;
  std::string log;
  std::string model = "sparsebody";
  std::string out_bvh;
  std::string out_json;
  std::string out_csv;
  std::string out_units = "cm";
  std::uint64_t seed = 1;
  BvhInputOptions input;
  bool realtime = false;
  std::vector<std::string> publish;  // vmc | vrchat | osc, each optionally =HOST:PORT
};

// "vmc", "osc=192.168.1.20:9100", "vrchat=:9002" (the kind's default host or port where
// left out). A BVH is --out-bvh.
Result<PublisherConfig> parse_publish_option(const std::string& text) {
  const auto eq = text.find('=');
  const auto kind = publisher_kind_from_string(text.substr(0, eq));
  if (!kind || records_to_file(*kind))
    return Error{"--publish " + text + ": give vmc, vrchat or osc, optionally =HOST:PORT (files "
                 "are --out-bvh, --out-json and --out-csv)"};
  PublisherConfig p;
  p.kind = *kind;
  p.port = default_port(p.kind);
  if (eq != std::string::npos) {
    const std::string target = text.substr(eq + 1);
    const auto colon = target.rfind(':');
    if (const std::string host = target.substr(0, colon); !host.empty()) p.host = host;
    if (colon != std::string::npos) {
      const std::string port = target.substr(colon + 1);
      char* end = nullptr;
      const long v = std::strtol(port.c_str(), &end, 10);
      if (port.empty() || *end != '\0' || v < 1 || v > 65535)
        return Error{"--publish " + text + ": the port must be 1 to 65535"};
      p.port = static_cast<std::uint16_t>(v);
    }
  }
  return p;
}

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

// The daemon's wiring (daemon/session.hpp): the publishers, a BVH recorder for --out-bvh,
// real time or as fast as possible, until the input ends or Ctrl-C.
int run_replay(const ReplayOptions& o) {
  if (o.bvh.empty() == o.log.empty()) return fail("replay", Error{"give exactly one of --bvh or --log"});
  DaemonConfig config;
  config.file = "sparsebody replay";
  config.model = o.model;
  for (const std::string& text : o.publish) {
    auto p = parse_publish_option(text);
    if (!p) return fail("replay", p.error());
    config.publishers.push_back(p.value());
  }
  const auto unit = parse_unit_option("--out-units", o.out_units);
  if (!unit) return fail("replay", unit.error());
  const std::pair<PublisherConfig::Kind, const std::string*> files[] = {
      {PublisherConfig::Kind::bvh, &o.out_bvh},
      {PublisherConfig::Kind::json, &o.out_json},
      {PublisherConfig::Kind::csv, &o.out_csv}};
  for (const auto& [kind, path] : files) {
    if (path->empty()) continue;
    PublisherConfig file;
    file.kind = kind;
    file.path = *path;
    file.overwrite = true;
    file.unit = unit.value();
    config.publishers.push_back(file);
  }
  if (config.publishers.empty())
    return fail("replay", Error{"give --out-bvh, --out-json or --out-csv to write the body, or "
                                "--publish to send it out"});
  // A receiver cannot take a recording's datagrams in a fraction of a second.
  const bool realtime = o.realtime || !o.publish.empty();
  const Playback playback{realtime ? Playback::Pace::real_time : Playback::Pace::as_fast_as_possible,
                          1.0, false};

  auto in = open_replay_input(o.bvh, o.log, o.input, o.seed, playback);
  if (!in) return fail("replay", in.error());
  const Skeleton skeleton = in.value().skeleton;
  const std::string skeleton_from = in.value().skeleton_from;

  std::vector<std::unique_ptr<DeviceSource>> sources;
  sources.push_back(std::move(in.value().source));
  auto session = Session::create(config, std::move(sources), skeleton);
  if (!session) return fail("replay", session.error());
  Session& s = *session.value();
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const auto t0 = std::chrono::steady_clock::now();
  s.start();
  while (!s.finished() && !g_interrupted.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(realtime ? 20 : 1));
  const Status stopped = s.stop();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!stopped) return fail("replay", stopped.error());
  auto snapshot = std::make_unique<SessionSnapshot>();
  s.snapshot(*snapshot);
  if (snapshot->ticks == 0) return fail("replay", Error{"no tick is covered by all three devices"});
  std::cout << "sparsebody replay: " << (o.bvh.empty() ? o.log : o.bvh) << ": " << snapshot->ticks
            << " ticks at " << s.rate_hz() << " Hz in " << wall << " s by " << o.model
            << ", skeleton from " << skeleton_from;
  if (snapshot->ticks > snapshot->valid_ticks)
    std::cout << ", " << snapshot->ticks - snapshot->valid_ticks << " ticks with a lost device";
  if (snapshot->sample_to_send.count() > 0)
    std::cout << "; sample to datagram p50 " << snapshot->sample_to_send.percentile_ms(0.5)
              << " ms, p99 " << snapshot->sample_to_send.percentile_ms(0.99) << " ms";
  std::cout << "\n";
  for (const auto& p : s.publishers()) {
    const PublisherStats st = p->stats();
    std::cout << "  " << p->kind() << " " << p->target() << ": " << st.ticks << " ticks";
    if (p->networked())
      std::cout << ", " << st.send.datagrams << " datagrams, " << st.send.failures()
                << " not delivered";
    std::cout << "\n";
  }
  return g_interrupted.load() ? 130 : 0;
}

}  // namespace

void register_replay(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Run a BVH (through simulated devices) or a device log through the model, as "
                "the daemon does: write the body as BVH, JSON Lines or CSV, and/or publish it");
  cmd->add_option("--bvh", o->bvh, "Source motion: simulated devices with default noise");
  cmd->add_option("--log", o->log, "Device log (CSV); the skeleton comes from calibrating on it");
  cmd->add_option("--model", o->model, "Model name or weight file")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Simulator seed (with --bvh)")->capture_default_str();
  cmd->add_option("--out-bvh", o->out_bvh, "Estimated body (canonical skeleton, input's world frame)");
  cmd->add_option("--out-json", o->out_json,
                  "Every tick as JSON Lines: time, validity, joints' and devices' poses in metres "
                  "(docs/replay-output.md)");
  cmd->add_option("--out-csv", o->out_csv, "Every tick as one CSV row (docs/replay-output.md)");
  cmd->add_option("--out-units", o->out_units, "Length unit of the output BVH (JSON and CSV are in metres)")->capture_default_str();
  cmd->add_flag("--realtime", o->realtime,
                "Play the input at its own pace, as devices would report it (implied by --publish)");
  cmd->add_option("--publish", o->publish,
                  "Send the body out as the daemon does, in real time: vmc, vrchat or osc, each "
                  "optionally =HOST:PORT (default targets: vmc 127.0.0.1:39539, vrchat :9000, "
                  "osc :9100); repeatable");
  o->input.add_to(*cmd);
  cmd->callback([o, &status] { status.code = run_replay(*o); });
}

}  // namespace sparsebody::cli
