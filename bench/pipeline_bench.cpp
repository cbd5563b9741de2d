// Pipeline costs: one live tick of a tracker without a model (samples in, aligned tick,
// features), offline throughput of a 60 s log as a multiple of real time, and the latency each
// late-device policy adds in a live replay of a simulated log (counters p50_ms/p99_ms,
// in data time: when the tick could be emitted minus the tick instant).
#include <benchmark/benchmark.h>

#include <algorithm>

#include "drivers/simulated/simulated_source.hpp"
#include "mocap/demo_motion.hpp"
#include "pipeline/aligner.hpp"
#include "tracker/offline_replay.hpp"

namespace sparsebody {
namespace {

constexpr double kSeconds = 60.0;

const std::vector<DeviceSample>& samples() {
  static const auto s =
      simulate_devices(make_demo_motion(kSeconds, 30.0), default_simulator_settings());
  return s;
}

// One tracker tick without a model (samples in, aligned tick, features, calibration), fed
// by the simulated devices of the demo motion, looped.
void BM_LiveTick(benchmark::State& state) {
  auto source = create_simulated_source(make_demo_motion(kSeconds, 30.0),
                                        default_simulator_settings(),
                                        Playback{Playback::Pace::as_fast_as_possible, 1.0, true});
  auto tracker = BodyTracker::create(nullptr);
  TrackerTick tick;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    bool ticked = false;
    while (!ticked) {
      DeviceSample s;
      source->read(kEndOfTime, std::span<DeviceSample>(&s, 1));
      tracker.value().push(s);
      while (tracker.value().poll(s.t_ns, tick)) {
        ticked = true;
        ++ticks;
      }
    }
    benchmark::DoNotOptimize(tick.features);
  }
  state.SetItemsProcessed(ticks);
}
BENCHMARK(BM_LiveTick);

// A 60 s log replayed offline through a tracker without a model, as a multiple of real time.
void BM_OfflineFeatures(benchmark::State& state) {
  std::size_t frames = 0;
  for (auto _ : state) {
    auto source = create_recorded_source({}, samples(), Playback{});
    auto tracker = BodyTracker::create(nullptr);
    frames = replay_offline(tracker.value(), *source, [](const TrackerTick& t) {
               benchmark::DoNotOptimize(t.features);
             }).value().ticks;
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames * state.iterations()), benchmark::Counter::kIsRate);
  state.counters["real_time_x"] = benchmark::Counter(
      kSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OfflineFeatures)->Unit(benchmark::kMillisecond);

void BM_LiveLatency(benchmark::State& state) {
  AlignerConfig config;
  config.policy = state.range(0) == 0 ? LatePolicy::wait : LatePolicy::extrapolate;
  std::vector<double> latency_ms;
  for (auto _ : state) {
    latency_ms.clear();
    Aligner al(config);
    AlignedFrame f;
    const auto poll = [&](TimeNs now) {
      while (al.next_tick(now, f)) latency_ms.push_back(static_cast<double>(now - f.t_ns) * 1e-6);
    };
    for (const auto& s : samples()) {
      // A timer fires at every tick instant before later samples arrive.
      while (config.policy == LatePolicy::extrapolate && al.has_grid() &&
             al.next_tick_time() <= s.t_ns) {
        const std::size_t n = latency_ms.size();
        poll(al.next_tick_time());
        if (latency_ms.size() == n) break;
      }
      al.push(s);
      poll(s.t_ns);
    }
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  const auto at = [&](double q) {
    return latency_ms[static_cast<std::size_t>(q * static_cast<double>(latency_ms.size() - 1))];
  };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p99_ms"] = at(0.99);
  state.counters["max_ms"] = latency_ms.back();
  state.SetLabel(config.policy == LatePolicy::wait ? "wait" : "extrapolate");
}
BENCHMARK(BM_LiveLatency)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sparsebody
