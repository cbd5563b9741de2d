#include "pipeline/feature_window.hpp"

#include <gtest/gtest.h>

namespace sparsebody {
namespace {

FeatureFrame frame(float v) {
  FeatureFrame f{};
  f.fill(v);
  return f;
}

TEST(FeatureWindow, KeepsTheLastSixtyOldestFirst) {
  ModelWindow w;
  EXPECT_EQ(ModelWindow::capacity(), 60u);
  for (int i = 0; i < 70; ++i) {
    w.push(frame(static_cast<float>(i)));
    EXPECT_EQ(w.size(), static_cast<std::size_t>(std::min(i + 1, 60)));
  }
  EXPECT_TRUE(w.full());
  EXPECT_EQ(w[0][0], 10.0f);
  EXPECT_EQ(w[59][0], 69.0f);
  EXPECT_EQ(w.newest()[53], 69.0f);
  std::vector<float> flat(60 * kFeatureCount);
  w.copy_to(flat.data());
  EXPECT_EQ(flat[0], 10.0f);
  EXPECT_EQ(flat[59 * kFeatureCount], 69.0f);
  w.clear();
  EXPECT_EQ(w.size(), 0u);
}

}  // namespace
}  // namespace sparsebody
