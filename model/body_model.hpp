// A loaded model: what it is (ModelInfo) and its network's weights, immutable once built and
// shared, so one loaded model serves any number of streams (model/body_stream.hpp) on any
// threads. The weight file's bytes are released as soon as the layers have copied them.
#pragma once

#include <memory>
#include <string>

#include "model/model_file.hpp"
#include "model/networks.hpp"

namespace sparsebody {

class BodyModel {
 public:
  // Reads and checks the weight file, builds the network, drops the file's bytes.
  static Result<std::shared_ptr<const BodyModel>> load(const std::string& path);
  static Result<std::shared_ptr<const BodyModel>> from_file(const ModelFile& file);
  // The non-learnt IK baseline (model/ik_baseline.hpp) behind the same interface.
  static std::shared_ptr<const BodyModel> ik_baseline();

  const ModelInfo& info() const { return info_; }
  const PoseNetwork& network() const { return *network_; }
  std::size_t parameters() const { return network_->parameters(); }

 private:
  BodyModel(ModelInfo info, std::unique_ptr<PoseNetwork> network)
      : info_(std::move(info)), network_(std::move(network)) {}

  ModelInfo info_;
  std::unique_ptr<PoseNetwork> network_;
};

}  // namespace sparsebody
