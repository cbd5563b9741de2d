#include "model/embedding_schedule.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "model/model_file.hpp"
#include "model/networks.hpp"

namespace sparsebody {
namespace {

TEST(EmbeddingSchedule, SourceTicksFollowTheDocumentedRule) {
  // Cadence 5: tick 0's embedding until the job started at tick 5 finishes at tick 9.
  const std::vector<std::uint64_t> want = {0, 0, 0, 0, 0, 0, 0, 0, 0, 5, 5, 5, 5, 5, 10};
  for (std::uint64_t t = 0; t < want.size(); ++t) EXPECT_EQ(embedding_source_tick(t, 5), want[t]) << t;
  for (std::uint64_t t = 0; t < 20; ++t) EXPECT_EQ(embedding_source_tick(t, 1), t);
  for (int n = 2; n < 9; ++n)
    for (std::uint64_t t = 0; t < 100; ++t) {
      const auto s = embedding_source_tick(t, n);
      EXPECT_EQ(s % static_cast<std::uint64_t>(n), 0u);
      EXPECT_LE(s, t);
      EXPECT_LT(t - s, static_cast<std::uint64_t>(2 * n - 1)) << n << " " << t;
    }
}

TEST(EmbeddingSchedule, EveryStageRunsExactlyOncePerJob) {
  for (int stages = 1; stages < 12; ++stages)
    for (int cadence = 2; cadence < 12; ++cadence) {
      int next = 0;
      for (int slot = 0; slot < cadence; ++slot) {
        const StageRange r = stages_for_slot(slot, cadence, stages);
        EXPECT_EQ(r.first, next);
        EXPECT_GE(r.last, r.first);
        EXPECT_LE(r.last - r.first, (stages + cadence - 1) / cadence);
        next = r.last;
      }
      EXPECT_EQ(next, stages);
    }
}

TEST(EmbeddingSchedule, StagedEncoderPassEqualsTheWholePass) {
  auto file = load_model_file(std::string(SPARSEBODY_SOURCE_DIR) +
                              "/model/testdata/parity_sparsebody.safetensors");
  ASSERT_TRUE(file.ok()) << file.error().message;
  const Architecture& a = file.value().arch;
  WindowEncoder whole, staged;
  for (WindowEncoder* e : {&whole, &staged})
    ASSERT_TRUE(e->load(file.value(), "encoder.encoder", static_cast<int>(kFeatureCount), a.window,
                        a.d_model, a.heads, a.ff, a.encoder_layers)
                    .ok());
  nn::MatrixRM frames = nn::MatrixRM::Random(a.window, static_cast<Eigen::Index>(kFeatureCount));
  auto whole_scratch = whole.make_scratch();
  auto staged_scratch = staged.make_scratch();
  const nn::Vector want = whole.forward(frames, whole_scratch);
  for (int stage = 0; stage < staged.stage_count(); ++stage)
    staged.run_stages(stage, stage + 1, frames, staged_scratch);
  const nn::Vector& got = staged.result(staged_scratch);
  ASSERT_EQ(got.size(), want.size());
  for (Eigen::Index k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], want[k]) << k;
}

}  // namespace
}  // namespace sparsebody
