// The C++ runtime against PyTorch on the fixtures training/sparsebody_train/export.py
// writes (small random networks, inputs, and PyTorch's streaming outputs).
#include <gtest/gtest.h>

#include "model/body_stream.hpp"

namespace sparsebody {
namespace {

const std::string kFixtures = std::string(SPARSEBODY_SOURCE_DIR) + "/model/testdata/";

struct Fixture {
  ModelFile file;
  std::vector<FeatureFrame> features;
  std::vector<Vec3> head;
  Skeleton skeleton;
};

Fixture load(const std::string& name) {
  auto f = load_model_file(kFixtures + "parity_" + name + ".safetensors");
  EXPECT_TRUE(f.ok()) << f.error().message;
  Fixture x{std::move(f.value()), {}, {}, {}};
  const TensorView* feats = x.file.weights.find("test.features");
  const TensorView* head = x.file.weights.find("test.head_device");
  const TensorView* skel = x.file.weights.find("test.skeleton");
  EXPECT_TRUE(feats && head && skel);
  const auto n = static_cast<std::size_t>(feats->shape[0]);
  x.features.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    for (std::size_t k = 0; k < kFeatureCount; ++k)
      x.features[t][k] = feats->as_f32()[t * kFeatureCount + k];
    x.head.emplace_back(head->as_f32()[3 * t], head->as_f32()[3 * t + 1],
                        head->as_f32()[3 * t + 2]);
  }
  for (std::size_t j = 0; j < kJointCount; ++j)
    x.skeleton.offsets[j] =
        Vec3(static_cast<double>(skel->as_f32()[3 * j]), static_cast<double>(skel->as_f32()[3 * j + 1]),
             static_cast<double>(skel->as_f32()[3 * j + 2]));
  return x;
}

class Parity : public ::testing::TestWithParam<std::string> {};

TEST_P(Parity, RawOutputsMatchPyTorch) {
  Fixture x = load(GetParam());
  auto net = make_network(x.file);
  ASSERT_TRUE(net.ok()) << net.error().message;
  const auto expected = x.file.weights.find("test.rot6d")->as_f32();
  ModelWindow window;
  PoseVector out{};
  const auto state = net.value()->make_state();
  double worst = 0.0;
  for (std::size_t t = 0; t < x.features.size(); ++t) {
    window.push(x.features[t]);
    net.value()->step(*state, window, x.skeleton, out);
    for (std::size_t k = 0; k < kPoseValues; ++k)
      worst =
          std::max(worst, static_cast<double>(std::abs(out[k] - expected[t * kPoseValues + k])));
  }
  EXPECT_LE(worst, 1e-4) << GetParam();
}

TEST_P(Parity, JointsMatchPyTorchWithinOneMillimetre) {
  Fixture x = load(GetParam());
  const auto world = x.file.weights.find("test.joints_world")->as_f32();
  const auto local = x.file.weights.find("test.joints_local")->as_f32();
  auto model = BodyModel::from_file(x.file);
  ASSERT_TRUE(model.ok()) << model.error().message;
  // Two streams of one model, interleaved tick by tick: each must match PyTorch alone, so
  // no state is shared between streams.
  BodyStream stream(model.value(), x.skeleton), other(model.value(), x.skeleton);
  BodyPose pose, other_pose;
  double worst_world = 0.0, worst_local = 0.0;
  for (std::size_t t = 0; t < x.features.size(); ++t) {
    stream.push(x.features[t], x.head[t], true, pose);
    other.push(x.features[x.features.size() - 1 - t], x.head[t], true, other_pose);
    for (std::size_t j = 0; j < kJointCount; ++j)
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = (t * kJointCount + j) * 3 + static_cast<std::size_t>(k);
        worst_world = std::max(worst_world,
                               std::abs(pose.world[j].position[k] - static_cast<double>(world[i])));
        worst_local = std::max(worst_local, std::abs(pose.pelvis_fixed[j].position[k] -
                                                     static_cast<double>(local[i])));
      }
  }
  EXPECT_LE(worst_world, 1e-3);
  EXPECT_LE(worst_local, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Models, Parity, ::testing::Values("sparsebody", "lstm", "avatarposer"),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace sparsebody
