#include "model/networks.hpp"

#include <algorithm>
#include <cmath>

#include "model/embedding_schedule.hpp"

namespace sparsebody {

void window_rows(const ModelWindow& window, int count, nn::MatrixRM& rows) noexcept {
  const auto have = static_cast<int>(window.size());
  for (int r = 0; r < count; ++r) {
    const int from = std::clamp(have - count + r, 0, have - 1);
    const FeatureFrame& f = window[static_cast<std::size_t>(from)];
    for (std::size_t k = 0; k < kFeatureCount; ++k) rows(r, static_cast<Eigen::Index>(k)) = f[k];
  }
}

Status WindowEncoder::load(const ModelFile& f, const std::string& prefix, int in_dim, int window,
                           int d, int heads, int ff, int layers) {
  window_ = window;
  d_ = d;
  if (auto s = input_.load(f, prefix + ".input", in_dim, d); !s) return s;
  auto q = f.tensor(prefix + ".query", {d});
  if (!q) return q.error();
  query_ = Eigen::Map<const nn::Vector>(q.value().data(), d);
  // Sinusoidal positions, computed as PyTorch does (float32 product, then sin/cos).
  positions_.resize(window + 1, d);
  for (int t = 0; t <= window; ++t)
    for (int i = 0; i < d; i += 2) {
      const float div =
          std::exp(static_cast<float>(i) * (-std::log(10000.0f) / static_cast<float>(d)));
      const float a = static_cast<float>(t) * div;
      positions_(t, i) = std::sin(a);
      if (i + 1 < d) positions_(t, i + 1) = std::cos(a);
    }
  layers_.resize(static_cast<std::size_t>(layers));
  for (int k = 0; k < layers; ++k) {
    const std::string name = prefix + ".layers." + std::to_string(k);
    if (auto s = layers_[static_cast<std::size_t>(k)].load(f, name, d, heads, ff,
                                                           nn::Activation::gelu);
        !s)
      return s;
  }
  return Ok{};
}

WindowEncoder::Scratch WindowEncoder::make_scratch() const {
  Scratch s;
  s.tokens.resize(window_ + 1, d_);
  for (const auto& layer : layers_) s.layers.push_back(layer.make_scratch(window_ + 1));
  s.out.resize(d_);
  return s;
}

const nn::Vector& WindowEncoder::forward(const nn::MatrixRM& frames, Scratch& s) const noexcept {
  run_stages(0, stage_count(), frames, s);
  return result(s);
}

void WindowEncoder::run_stages(int first, int last, const nn::MatrixRM& frames,
                               Scratch& s) const noexcept {
  for (int stage = first; stage < last; ++stage) {
    if (stage == 0) {
      input_.forward_rows(frames, s.tokens.bottomRows(window_));
      s.tokens.row(0) = query_.transpose();
      s.tokens += positions_;
      continue;
    }
    const auto index = static_cast<std::size_t>((stage - 1) / 2);
    // Only the query token's output is read after the last layer: compute just that row.
    const nn::Rows rows = index + 1 == layers_.size() ? nn::Rows{0, 1} : nn::Rows{};
    if ((stage - 1) % 2 == 0)
      layers_[index].forward_attention(s.tokens, rows, s.layers[index]);
    else
      layers_[index].forward_feed_forward(s.tokens, rows, s.layers[index]);
  }
}

const nn::Vector& WindowEncoder::result(Scratch& s) const noexcept {
  s.out = s.tokens.row(0).transpose();
  return s.out;
}

namespace {

// The parameters of a file's tensors that the networks read (the test fixtures' "test."
// reference tensors are not parameters).
std::size_t file_parameters(const ModelFile& f) {
  std::size_t n = 0;
  for (const auto& [name, t] : f.weights.tensors())
    if (name.rfind("test.", 0) != 0) n += static_cast<std::size_t>(t.element_count());
  return n;
}

class SparsebodyNetwork final : public PoseNetwork {
 public:
  struct State final : NetworkState {
    WindowEncoder::Scratch encoder;
    nn::Lstm::State lstm;
    nn::MatrixRM rows;
    nn::Vector me, input, pose;
    int cadence = 1;
    int default_cadence = 1;
    std::uint64_t ticks = 0;
    bool job_running = false;

    void reset() noexcept override {
      nn::Lstm::reset(lstm);
      ticks = 0;
      job_running = false;
    }
    void set_embedding_cadence(int t) noexcept override {
      cadence = t > 0 ? t : default_cadence;
      job_running = false;  // a job's stages are shared out for the old cadence
    }
    int embedding_cadence() const noexcept override { return cadence; }
  };

  Status load(const ModelFile& f) {
    const Architecture& a = f.arch;
    arch_ = a;
    if (auto s = encoder_.load(f, "encoder.encoder", static_cast<int>(kFeatureCount), a.window,
                               a.d_model, a.heads, a.ff, a.encoder_layers);
        !s)
      return s;
    if (auto s = mapper_.load(f, "sequence.me_mapper", a.d_model, a.me_mapped); !s) return s;
    if (auto s = lstm_.load(f, "sequence.lstm", a.me_mapped + static_cast<int>(kFeatureCount),
                            a.lstm_hidden, a.lstm_layers, a.lstm_warm_up);
        !s)
      return s;
    if (auto s = head_.load(f, "sequence.head", a.lstm_hidden, kPoseValues); !s) return s;
    parameters_ = file_parameters(f);
    return Ok{};
  }

  std::unique_ptr<NetworkState> make_state() const override {
    auto s = std::make_unique<State>();
    s->encoder = encoder_.make_scratch();
    s->lstm = lstm_.make_state();
    s->rows.resize(arch_.window, static_cast<Eigen::Index>(kFeatureCount));
    s->me = nn::Vector::Zero(arch_.d_model);
    s->input.resize(arch_.me_mapped + static_cast<int>(kFeatureCount));
    s->pose.resize(kPoseValues);
    s->cadence = s->default_cadence = arch_.me_cadence;
    return s;
  }

  void step(NetworkState& base, const ModelWindow& window, const Skeleton& /*skeleton*/,
            PoseVector& out) const noexcept override {
    auto& s = static_cast<State&>(base);
    update_embedding(window, s);
    ++s.ticks;
    const auto mapped = mapper_.out();
    mapper_.forward(s.me, s.input.head(mapped));
    const FeatureFrame& x = window.newest();
    for (std::size_t k = 0; k < kFeatureCount; ++k)
      s.input[mapped + static_cast<Eigen::Index>(k)] = x[k];
    head_.forward(lstm_.step(s.input, s.lstm), s.pose);
    std::copy(s.pose.data(), s.pose.data() + kPoseValues, out.begin());
  }

  std::size_t parameters() const override { return parameters_; }

 private:
  // model/embedding_schedule.hpp: inline at stream start and at cadence 1, otherwise a
  // job over the window of tick k = N, 2N, ... whose stages are shared out over N ticks.
  void update_embedding(const ModelWindow& window, State& s) const noexcept {
    if (s.ticks == 0 || s.cadence == 1) {
      window_rows(window, arch_.window, s.rows);
      s.me = encoder_.forward(s.rows, s.encoder);
      return;
    }
    const auto slot = static_cast<int>(s.ticks % static_cast<std::uint64_t>(s.cadence));
    if (slot == 0) {
      window_rows(window, arch_.window, s.rows);  // the job's window, kept until it finishes
      s.job_running = true;
    }
    if (!s.job_running) return;
    const StageRange r = stages_for_slot(slot, s.cadence, encoder_.stage_count());
    encoder_.run_stages(r.first, r.last, s.rows, s.encoder);
    if (slot == s.cadence - 1) {
      s.me = encoder_.result(s.encoder);
      s.job_running = false;
    }
  }

  Architecture arch_;
  WindowEncoder encoder_;
  nn::Linear mapper_, head_;
  nn::Lstm lstm_;
  std::size_t parameters_ = 0;
};

class LstmNetwork final : public PoseNetwork {
 public:
  struct State final : NetworkState {
    nn::Lstm::State lstm;
    nn::Vector input, pose;
    void reset() noexcept override { nn::Lstm::reset(lstm); }
  };

  Status load(const ModelFile& f) {
    const Architecture& a = f.arch;
    if (auto s = lstm_.load(f, "sequence.lstm", static_cast<int>(kFeatureCount), a.lstm_hidden,
                            a.lstm_layers, a.lstm_warm_up);
        !s)
      return s;
    if (auto s = head_.load(f, "sequence.head", a.lstm_hidden, kPoseValues); !s) return s;
    parameters_ = file_parameters(f);
    return Ok{};
  }

  std::unique_ptr<NetworkState> make_state() const override {
    auto s = std::make_unique<State>();
    s->lstm = lstm_.make_state();
    s->input.resize(static_cast<Eigen::Index>(kFeatureCount));
    s->pose.resize(kPoseValues);
    return s;
  }

  void step(NetworkState& base, const ModelWindow& window, const Skeleton& /*skeleton*/,
            PoseVector& out) const noexcept override {
    auto& s = static_cast<State&>(base);
    const FeatureFrame& x = window.newest();
    for (std::size_t k = 0; k < kFeatureCount; ++k) s.input[static_cast<Eigen::Index>(k)] = x[k];
    head_.forward(lstm_.step(s.input, s.lstm), s.pose);
    std::copy(s.pose.data(), s.pose.data() + kPoseValues, out.begin());
  }

  std::size_t parameters() const override { return parameters_; }

 private:
  nn::Lstm lstm_;
  nn::Linear head_;
  std::size_t parameters_ = 0;
};

class AvatarPoserNetwork final : public PoseNetwork {
 public:
  struct State final : NetworkState {
    nn::MatrixRM rows, tokens;
    std::vector<nn::EncoderLayer::Scratch> layers;
    nn::Vector last, hidden, global, local;
    void reset() noexcept override {}
  };

  Status load(const ModelFile& f) {
    const Architecture& a = f.arch;
    window_ = a.ap_window;
    d_ = a.ap_d_model;
    if (auto s = input_.load(f, "avatarposer.input", static_cast<int>(kFeatureCount), a.ap_d_model);
        !s)
      return s;
    layers_.resize(static_cast<std::size_t>(a.ap_layers));
    for (int k = 0; k < a.ap_layers; ++k) {
      const std::string name = "avatarposer.layers." + std::to_string(k);
      if (auto s = layers_[static_cast<std::size_t>(k)].load(f, name, a.ap_d_model, a.ap_heads,
                                                             a.ap_ff, nn::Activation::relu);
          !s)
        return s;
    }
    const int d = a.ap_d_model;
    if (auto s = global1_.load(f, "avatarposer.global_head.0", d, d); !s) return s;
    if (auto s = global2_.load(f, "avatarposer.global_head.2", d, 6); !s) return s;
    if (auto s = local1_.load(f, "avatarposer.local_head.0", d, d); !s) return s;
    if (auto s = local2_.load(f, "avatarposer.local_head.2", d, kPoseValues - 6); !s) return s;
    parameters_ = file_parameters(f);
    return Ok{};
  }

  std::unique_ptr<NetworkState> make_state() const override {
    auto s = std::make_unique<State>();
    s->rows.resize(window_, static_cast<Eigen::Index>(kFeatureCount));
    s->tokens.resize(window_, d_);
    for (const auto& layer : layers_) s->layers.push_back(layer.make_scratch(window_));
    s->last.resize(d_);
    s->hidden.resize(d_);
    s->global.resize(6);
    s->local.resize(kPoseValues - 6);
    return s;
  }

  void step(NetworkState& base, const ModelWindow& window, const Skeleton& /*skeleton*/,
            PoseVector& out) const noexcept override {
    auto& s = static_cast<State&>(base);
    window_rows(window, window_, s.rows);
    input_.forward_rows(s.rows, s.tokens);
    // The heads read the newest token only: the last layer computes just that row.
    for (std::size_t k = 0; k < layers_.size(); ++k) {
      const nn::Rows rows = k + 1 == layers_.size() ? nn::Rows{window_ - 1, 1} : nn::Rows{};
      layers_[k].forward_attention(s.tokens, rows, s.layers[k]);
      layers_[k].forward_feed_forward(s.tokens, rows, s.layers[k]);
    }
    s.last = s.tokens.row(window_ - 1).transpose();
    global1_.forward(s.last, s.hidden);
    nn::activate(s.hidden, nn::Activation::relu);
    global2_.forward(s.hidden, s.global);
    local1_.forward(s.last, s.hidden);
    nn::activate(s.hidden, nn::Activation::relu);
    local2_.forward(s.hidden, s.local);
    std::copy(s.global.data(), s.global.data() + 6, out.begin());
    std::copy(s.local.data(), s.local.data() + kPoseValues - 6, out.begin() + 6);
  }

  std::size_t parameters() const override { return parameters_; }

 private:
  int window_ = 40, d_ = 256;
  nn::Linear input_, global1_, global2_, local1_, local2_;
  std::vector<nn::EncoderLayer> layers_;
  std::size_t parameters_ = 0;
};

template <class Net>
Result<std::unique_ptr<PoseNetwork>> build(const ModelFile& file) {
  auto net = std::make_unique<Net>();
  if (auto s = net->load(file); !s) return s.error();
  return std::unique_ptr<PoseNetwork>(std::move(net));
}

}  // namespace

Result<std::unique_ptr<PoseNetwork>> make_network(const ModelFile& file) {
  switch (file.kind) {
    case ModelKind::sparsebody:
      return build<SparsebodyNetwork>(file);
    case ModelKind::lstm:
      return build<LstmNetwork>(file);
    case ModelKind::avatarposer:
      return build<AvatarPoserNetwork>(file);
    case ModelKind::ik:
      break;
  }
  return Error{"unknown model kind"};
}

}  // namespace sparsebody
