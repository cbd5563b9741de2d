// One tick of the shipped default model (window, network, 6D, FK, anchoring), at its
// default embedding cadence and with the embedding recomputed every tick, next to the
// LSTM-only path as the in-run baseline. `sparsebody bench` adds p50/p99 and PyTorch.
#include <benchmark/benchmark.h>

#include "model/body_stream.hpp"
#include "core/random.hpp"

namespace sparsebody {
namespace {

void run(benchmark::State& state, const char* model, int cadence) {
  auto loaded =
      BodyModel::load(std::string(SPARSEBODY_SOURCE_DIR) + "/model/weights/" + model + ".safetensors");
  if (!loaded) {
    state.SkipWithError(loaded.error().message.c_str());
    return;
  }
  BodyStream stream(loaded.value(), Skeleton::standard());
  if (cadence > 0) stream.set_embedding_cadence(cadence);
  Random rng(1);
  std::vector<FeatureFrame> x(600);
  for (auto& f : x)
    for (auto& v : f) v = static_cast<float>(0.3 * rng.normal());
  BodyPose pose;
  std::size_t i = 0;
  for (auto _ : state) {
    stream.push(x[i++ % x.size()], Vec3(0, 1.6, 0), true, pose);
    benchmark::DoNotOptimize(pose.world[0].position);
  }
}

void BM_SparsebodyDefaultCadence(benchmark::State& s) { run(s, "sparsebody", 0); }
void BM_SparsebodyEveryTick(benchmark::State& s) { run(s, "sparsebody", 1); }
void BM_LstmBaseline(benchmark::State& s) { run(s, "lstm", 0); }
void BM_AvatarPoserBaseline(benchmark::State& s) { run(s, "avatarposer", 0); }
BENCHMARK(BM_SparsebodyDefaultCadence)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SparsebodyEveryTick)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LstmBaseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AvatarPoserBaseline)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sparsebody
