// The networks a weight file can hold, and the IK baseline behind the same interface. A
// network is its weights only, immutable once loaded and shared by every stream; what a
// stream carries from tick to tick (LSTM state, the embedding job, scratch buffers) is a
// NetworkState made for it. Each step turns the window of recent features (oldest first,
// padded with the oldest frame while the window fills) into 22 x 6D: root global
// orientation then 21 local rotations.
#pragma once

#include <array>
#include <memory>

#include "core/conventions.hpp"
#include "core/skeleton.hpp"
#include "model/layers.hpp"
#include "pipeline/feature_window.hpp"

namespace sparsebody {

using PoseVector = std::array<float, kPoseValues>;

class NetworkState {
 public:
  virtual ~NetworkState() = default;
  // A new stream: the next step is its first tick.
  virtual void reset() noexcept = 0;
  // How often (in ticks) the motion embedding is recomputed; 0 for networks without one.
  virtual void set_embedding_cadence(int /*ticks*/) noexcept {}
  virtual int embedding_cadence() const noexcept { return 0; }
};

class PoseNetwork {
 public:
  virtual ~PoseNetwork() = default;
  // Every buffer a stream needs, sized here so that a step allocates nothing.
  virtual std::unique_ptr<NetworkState> make_state() const = 0;
  // One tick: the window already holds this tick's features as its newest frame. `state`
  // is one this network made; `skeleton` is the stream's (the IK baseline reaches with it).
  virtual void step(NetworkState& state, const ModelWindow& window, const Skeleton& skeleton,
                    PoseVector& out) const noexcept = 0;
  virtual std::size_t parameters() const = 0;
};

// MotionCLIP-style encoder over a window: query token + per-frame Linear + sinusoidal
// positions + post-norm layers; returns the query's output.
class WindowEncoder {
 public:
  struct Scratch {
    nn::MatrixRM tokens;
    std::vector<nn::EncoderLayer::Scratch> layers;
    nn::Vector out;
  };
  Status load(const ModelFile& f, const std::string& prefix, int in_dim, int window, int d,
              int heads, int ff, int layers);
  Scratch make_scratch() const;
  // `frames` holds window rows of in_dim features, oldest first.
  const nn::Vector& forward(const nn::MatrixRM& frames, Scratch& s) const noexcept;

  // The same pass in stages, so that it can be spread over ticks: stage 0 projects the
  // frames into tokens, then each layer's attention and feed-forward halves in turn.
  int stage_count() const { return 1 + 2 * static_cast<int>(layers_.size()); }
  void run_stages(int first, int last, const nn::MatrixRM& frames, Scratch& s) const noexcept;
  // The query token's output after the last stage.
  const nn::Vector& result(Scratch& s) const noexcept;

 private:
  nn::Linear input_;
  nn::Vector query_;
  nn::MatrixRM positions_;
  std::vector<nn::EncoderLayer> layers_;
  int window_ = 0, d_ = 0;
};

// Loads the network the file describes, or an Error naming file and tensor.
Result<std::unique_ptr<PoseNetwork>> make_network(const ModelFile& file);

// Copies the newest `count` frames of the window into rows (oldest first), repeating the
// oldest frame where the window has fewer. Shared by every network and by the tests.
void window_rows(const ModelWindow& window, int count, nn::MatrixRM& rows) noexcept;

}  // namespace sparsebody
