// Offline throughput of the sim stage: BVH parsing, retargeting and device simulation
// of a 60 s take, each reported as a multiple of real time (real_time_x counter).
#include <benchmark/benchmark.h>

#include "mocap/bvh_reader.hpp"
#include "mocap/bvh_writer.hpp"
#include "mocap/demo_motion.hpp"
#include "drivers/simulated/device_simulator.hpp"
#include "mocap/retarget.hpp"

namespace sparsebody {
namespace {

constexpr double kSeconds = 60.0;

const std::string& take_text() {
  static const std::string text = format_bvh(make_demo_motion(kSeconds, 30.0));
  return text;
}

void report(benchmark::State& state) {
  state.counters["real_time_x"] = benchmark::Counter(
      kSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ParseBvh(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(parse_bvh(take_text(), "take.bvh"));
  report(state);
}
BENCHMARK(BM_ParseBvh)->Unit(benchmark::kMillisecond);

void BM_Retarget(benchmark::State& state) {
  const auto doc = parse_bvh(take_text(), "take.bvh");
  for (auto _ : state) benchmark::DoNotOptimize(retarget_to_canonical(doc.value()));
  report(state);
}
BENCHMARK(BM_Retarget)->Unit(benchmark::kMillisecond);

void BM_SimulateDevices(benchmark::State& state) {
  const Motion m = make_demo_motion(kSeconds, 30.0);
  const SimulatorSettings s = default_simulator_settings();
  for (auto _ : state) benchmark::DoNotOptimize(simulate_devices(m, s));
  report(state);
}
BENCHMARK(BM_SimulateDevices)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sparsebody
