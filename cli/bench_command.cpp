#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "model/model_catalog.hpp"
#include "core/time.hpp"
#include "drivers/simulated/simulated_source.hpp"
#include "mocap/demo_motion.hpp"
#include "tracker/body_tracker.hpp"

namespace sparsebody::cli {
namespace {

struct BenchOptions {
  std::string model = "sparsebody";
  int frames = 3000;
  bool json = false;
  bool no_torch = false;
};

struct Latency {
  double p50_ms = 0, p99_ms = 0, mean_ms = 0;
  double stream_start_ms = 0;  // a stream's first tick: LSTM warm-up, first embedding inline
};

double elapsed_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Ticks of a tracker fed by looping simulated devices (the demo motion), each timed from
// the first sample pushed for it to the end of the poll that produced it: alignment,
// features, network, 6D decoding, FK and anchoring, as the daemon runs them.
class TickTimer {
 public:
  explicit TickTimer(BodyTracker& tracker)
      : tracker_(tracker),
        source_(create_simulated_source(make_demo_motion(20.0, 60.0), default_simulator_settings(),
                                        Playback{Playback::Pace::as_fast_as_possible, 1.0, true})) {}

  // One tick's milliseconds.
  double next() {
    double ms = 0.0;
    for (;;) {
      DeviceSample s;
      source_->read(kEndOfTime, std::span<DeviceSample>(&s, 1));
      const auto t0 = std::chrono::steady_clock::now();
      tracker_.push(s);
      const bool ticked = tracker_.poll(s.t_ns, tick_);
      ms += elapsed_ms(t0);
      if (ticked) return ms;
    }
  }

 private:
  BodyTracker& tracker_;
  std::unique_ptr<DeviceSource> source_;
  TrackerTick tick_;
};

// Median over several streams of the first tick's latency (not in the per-tick figures,
// which skip each run's first 50 ticks as the PyTorch side does).
double stream_start_latency(BodyTracker& tracker, TickTimer& timer) {
  std::vector<double> ms;
  for (int k = 0; k < 21; ++k) {
    tracker.reset();
    ms.push_back(timer.next());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

Latency measure(BodyTracker& tracker, int frames) {
  TickTimer timer(tracker);
  Latency l;
  l.stream_start_ms = stream_start_latency(tracker, timer);
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(frames));
  tracker.reset();
  for (int i = 0; i < frames; ++i) {
    const double t = timer.next();
    if (i >= 50) ms.push_back(t);
  }
  std::sort(ms.begin(), ms.end());
  l.p50_ms = ms[ms.size() / 2];
  l.p99_ms = ms[static_cast<std::size_t>(0.99 * static_cast<double>(ms.size() - 1))];
  for (double v : ms) l.mean_ms += v / static_cast<double>(ms.size());
  return l;
}

// The same network in PyTorch eager, single-threaded, via the training package.
nlohmann::json torch_latency(const std::string& path, int frames, int cadence) {
  const std::string cmd =
      std::string("cd '") + SPARSEBODY_SOURCE_DIR + "/training' && /usr/bin/python3 -m " +
      "sparsebody_train.bench_torch --threads 1 --model '" + path + "' --frames " +
      std::to_string(frames) + (cadence > 0 ? " --cadence " + std::to_string(cadence) : "") +
      " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return nullptr;
  std::string out;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (pclose(p) != 0) return nullptr;
  const auto j = nlohmann::json::parse(out, nullptr, false);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}

int run_bench(const BenchOptions& o) {
  // Absolute: the PyTorch side runs from the training folder.
  const std::string path = std::filesystem::absolute(model_path(o.model)).string();
  auto model = load_model(o.model);
  if (!model) return fail("bench", model.error());
  auto tracker = BodyTracker::create(model.value());
  if (!tracker) return fail("bench", tracker.error());
  const int cadence = tracker.value().body_stream()->embedding_cadence();
  nlohmann::json out = {{"model", o.model}, {"frames", o.frames}, {"threads", 1}};
  std::vector<std::pair<std::string, int>> runs = {{"default", cadence}};
  if (cadence > 1) runs.emplace_back("every_frame", 1);
  for (const auto& [label, k] : runs) {
    if (k > 0) tracker.value().set_embedding_cadence(k);
    const Latency l = measure(tracker.value(), o.frames);
    nlohmann::json r = {{"cadence", k > 0 ? nlohmann::json(k) : nlohmann::json(nullptr)},
                        {"cpp_p50_ms", l.p50_ms},
                        {"cpp_p99_ms", l.p99_ms},
                        {"cpp_mean_ms", l.mean_ms},
                        {"cpp_stream_start_ms", l.stream_start_ms}};
    if (!o.no_torch && o.model != "ik") {
      const auto t = torch_latency(path, std::min(o.frames, 2000), k);
      if (t.is_object()) {
        r["torch_p50_ms"] = t["p50_ms"];
        r["torch_p99_ms"] = t["p99_ms"];
        r["torch_mean_ms"] = t["mean_ms"];
        r["speedup_p50"] = t["p50_ms"].get<double>() / l.p50_ms;
        r["speedup_p99"] = t["p99_ms"].get<double>() / l.p99_ms;
        r["speedup_mean"] = t["mean_ms"].get<double>() / l.mean_ms;
      } else {
        r["torch"] = "unavailable (/usr/bin/python3 with torch not found)";
      }
    }
    out[label] = r;
  }
  if (o.json) {
    std::cout << out.dump(1) << "\n";
    return 0;
  }
  std::cout << "sparsebody bench: " << o.model << ", " << o.frames << " ticks, 1 thread\n";
  for (const auto& [label, k] : runs) {
    const auto& r = out[label];
    const std::string schedule = k > 0 ? fmt::format("cadence {:>2}", k) : "no embedding";
    std::cout << fmt::format("  {:<12} {}: C++ p50 {:.4f} ms, p99 {:.4f} ms", label, schedule,
                             r["cpp_p50_ms"].get<double>(), r["cpp_p99_ms"].get<double>());
    if (r.contains("torch_p50_ms"))
      std::cout << fmt::format(
          "; PyTorch eager p50 {:.4f} ms, p99 {:.4f} ms; {:.1f}x faster (p50), {:.1f}x (p99), "
          "{:.1f}x (mean)",
          r["torch_p50_ms"].get<double>(), r["torch_p99_ms"].get<double>(),
          r["speedup_p50"].get<double>(), r["speedup_p99"].get<double>(),
          r["speedup_mean"].get<double>());
    std::cout << fmt::format("\n  {:<12} a stream's first tick (warm-up, embedding inline): {:.4f} ms\n",
                             "", r["cpp_stream_start_ms"].get<double>());
  }
  return 0;
}

}  // namespace

void register_bench(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Per-tick latency of a model, and of the same network in PyTorch");
  cmd->add_option("--model", o->model, "Model name or weight file")->capture_default_str();
  cmd->add_option("--frames", o->frames, "Ticks to time")
      ->check(finite_range(100, 1000000))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--no-torch", o->no_torch, "Skip the PyTorch comparison");
  cmd->callback([o, &status] { status.code = run_bench(*o); });
}

}  // namespace sparsebody::cli
