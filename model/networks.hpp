// The three exported networks, built from a ModelFile's architecture. Each turns the
// window of recent features (oldest first, padded with the oldest frame while the
// window fills) into 22 x 6D: root global orientation then 21 local rotations.
#pragma once

#include <array>
#include <memory>

#include "model/layers.hpp"
#include "pipeline/feature_window.hpp"

namespace sparsebody {

inline constexpr int kPoseValues = 132;
using PoseVector = std::array<float, kPoseValues>;

// MotionCLIP-style encoder over a window: query token + per-frame Linear + sinusoidal
// positions + post-norm layers; returns the query's output.
class WindowEncoder {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int in_dim, int window, int d,
              int heads, int ff, int layers);
  // `frames` holds window rows of in_dim features, oldest first.
  const nn::Vector& forward(const nn::MatrixRM& frames);

  // The same pass in stages, so that it can be spread over ticks: stage 0 projects the
  // frames into tokens, then each layer's attention and feed-forward halves in turn.
  int stage_count() const { return 1 + 2 * static_cast<int>(layers_.size()); }
  void run_stages(int first, int last, const nn::MatrixRM& frames);
  // The query token's output after the last stage.
  const nn::Vector& result();

 private:
  nn::Linear input_;
  nn::Vector query_;
  nn::MatrixRM positions_, projected_, tokens_;
  std::vector<nn::EncoderLayer> layers_;
  nn::Vector out_;
};

class PoseNetwork {
 public:
  virtual ~PoseNetwork() = default;
  virtual void reset() = 0;
  // One tick: the window already holds this tick's features as its newest frame.
  virtual void step(const ModelWindow& window, PoseVector& out) = 0;
  // How often (in ticks) the motion embedding is recomputed; networks without one ignore it.
  virtual void set_embedding_cadence(int /*ticks*/) {}
  virtual int embedding_cadence() const { return 0; }
};

// Loads the network the file describes, or an Error naming file and tensor.
Result<std::unique_ptr<PoseNetwork>> make_network(const ModelFile& file);

// Copies the newest `count` frames of the window into rows (oldest first), repeating the
// oldest frame where the window has fewer. Shared by every network and by the tests.
void window_rows(const ModelWindow& window, int count, nn::MatrixRM& rows);

}  // namespace sparsebody
