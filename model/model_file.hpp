// A model weight file: safetensors whose metadata carries everything needed to build the
// network (architecture, feature version, tick rate, training data hash). The loader
// checks all of it, and every tensor's shape, before anything runs.
#pragma once

#include <string>
#include <string_view>

#include "core/conventions.hpp"
#include "core/result.hpp"
#include "core/safetensors.hpp"
#include "pipeline/features.hpp"

namespace sparsebody {

// ik: the built-in non-learnt baseline (model/ik_baseline.hpp), which has no weight file.
enum class ModelKind { sparsebody, lstm, avatarposer, ik };
std::string_view to_string(ModelKind k);

struct Architecture {
  int window = static_cast<int>(kWindowTicks);  // sparse encoder window
  int d_model = 64, heads = 4, ff = 128, encoder_layers = 2;
  int me_mapped = 64, lstm_hidden = 128, lstm_layers = 3, me_cadence = 5;
  // Ticks the LSTM runs on a stream's first tick before that tick itself (optional key;
  // files written before it existed have none).
  int lstm_warm_up = 0;
  int ap_window = 40, ap_d_model = 256, ap_heads = 8, ap_ff = 512, ap_layers = 3;
};

// What a model is, from its file's metadata: everything but the weights.
struct ModelInfo {
  std::string source;  // the file it was loaded from ("" for the IK baseline)
  ModelKind kind = ModelKind::sparsebody;
  Architecture arch;
  double rate_hz = kModelRateHz;
  std::string data_hash;
  std::string written_by;  // metadata "sparsebody_version": the version that exported it
  // Which velocity features it was trained on (metadata "velocity_source"; absent: world).
  // replay computes features to match; eval refuses data that does not match. Normalised
  // models are the model card's ablation; a live daemon must refuse them.
  VelocitySource velocity_source = VelocitySource::world;
};

// A weight file as read: its description and the bytes of its tensors. The layers copy
// what they need (model/body_model.hpp), after which the file can be dropped.
struct ModelFile : ModelInfo {
  SafetensorsFile weights;

  // The float tensor `name` with exactly `shape`, or an Error naming file and tensor.
  Result<std::span<const float>> tensor(const std::string& name,
                                        std::vector<std::int64_t> shape) const {
    return weights.f32(name, shape);
  }
};

Result<ModelFile> load_model_file(const std::string& path);
Result<ModelFile> parse_model_file(SafetensorsFile file);

}  // namespace sparsebody
