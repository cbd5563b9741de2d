// A tick of the embedded model (feature window, network, 6D decoding, FK, anchoring)
// allocates nothing, for every network, at its default cadence and at every tick, nor does
// a stream's restart.
#include <gtest/gtest.h>

#include "../support/counting_allocator.hpp"
#include "model/body_estimator.hpp"

namespace sparsebody {
namespace {

TEST(ModelRealTime, NoHeapAllocationPerTick) {
  for (const char* name : {"sparsebody", "lstm", "avatarposer"}) {
    auto est = BodyEstimator::load(
        std::string(SPARSEBODY_SOURCE_DIR) + "/model/testdata/parity_" + name + ".safetensors",
        Skeleton::standard());
    ASSERT_TRUE(est.ok()) << est.error().message;
    for (int cadence : {0, 1}) {
      if (cadence) est.value().set_embedding_cadence(cadence);
      BodyPose pose;
      FeatureFrame x{};
      for (int warm = 0; warm < 3; ++warm) est.value().push(x, Vec3(0, 1.6, 0), true, pose);
      const long before = testing::allocations();
      for (int t = 0; t < 200; ++t) {
        if (t == 100) est.value().reset();  // a new stream: the LSTM warm-up runs
        x[static_cast<std::size_t>(t % 54)] = 0.01f * static_cast<float>(t);
        est.value().push(x, Vec3(0, 1.6, 0), true, pose);
      }
      EXPECT_EQ(testing::allocations() - before, 0) << name << " cadence " << cadence;
    }
  }
  auto ik = BodyEstimator::ik_baseline(Skeleton::standard());
  BodyPose pose;
  FeatureFrame x{};
  x[kRotationOffset] = x[kRotationOffset + 4] = 1.0f;
  const long before = testing::allocations();
  for (int t = 0; t < 100; ++t) ik.push(x, Vec3(0, 1.6, 0), true, pose);
  EXPECT_EQ(testing::allocations() - before, 0);
}

}  // namespace
}  // namespace sparsebody
