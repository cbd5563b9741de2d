#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/model_path.hpp"
#include "core/time.hpp"
#include "sim/random.hpp"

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

// Median over several streams of the first tick's latency (not in the per-tick figures,
// which skip each run's first 50 ticks as the PyTorch side does).
double stream_start_latency(BodyEstimator& est, const FeatureFrame& first) {
  std::vector<double> ms;
  BodyPose pose;
  for (int k = 0; k < 21; ++k) {
    est.reset();
    const auto t0 = std::chrono::steady_clock::now();
    est.push(first, Vec3(0, 1.6, 0), true, pose);
    ms.push_back(elapsed_ms(t0));
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

Latency measure(BodyEstimator& est, int frames) {
  Random rng(1);
  std::vector<FeatureFrame> x(static_cast<std::size_t>(frames));
  for (auto& f : x)
    for (auto& v : f) v = static_cast<float>(0.3 * rng.normal());
  Latency l;
  l.stream_start_ms = stream_start_latency(est, x[0]);
  std::vector<double> ms;
  ms.reserve(x.size());
  BodyPose pose;
  est.reset();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    est.push(x[i], Vec3(0, 1.6, 0), true, pose);
    const double t = elapsed_ms(t0);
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
  auto est = load_estimator(o.model, Skeleton::standard());
  if (!est) return fail("bench", est.error());
  const int cadence = est.value().embedding_cadence();
  nlohmann::json out = {{"model", o.model}, {"frames", o.frames}, {"threads", 1}};
  std::vector<std::pair<std::string, int>> runs = {{"default", cadence}};
  if (cadence > 1) runs.emplace_back("every_frame", 1);
  for (const auto& [label, k] : runs) {
    if (k > 0) est.value().set_embedding_cadence(k);
    const Latency l = measure(est.value(), o.frames);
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
      ->check(CLI::Range(100, 1000000))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--no-torch", o->no_torch, "Skip the PyTorch comparison");
  cmd->callback([o, &status] { status.code = run_bench(*o); });
}

}  // namespace sparsebody::cli
