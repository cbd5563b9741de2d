#include "model/networks.hpp"

#include <algorithm>
#include <cmath>

#include "model/embedding_schedule.hpp"

namespace sparsebody {

void window_rows(const ModelWindow& window, int count, nn::MatrixRM& rows) {
  const auto have = static_cast<int>(window.size());
  for (int r = 0; r < count; ++r) {
    const int from = std::clamp(have - count + r, 0, have - 1);
    const FeatureFrame& f = window[static_cast<std::size_t>(from)];
    for (std::size_t k = 0; k < kFeatureCount; ++k) rows(r, static_cast<Eigen::Index>(k)) = f[k];
  }
}

Status WindowEncoder::load(const ModelFile& f, const std::string& prefix, int in_dim, int window,
                           int d, int heads, int ff, int layers) {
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
    if (auto s = layers_[static_cast<std::size_t>(k)].load(f, name, d, heads, ff, window + 1,
                                                           nn::Activation::gelu);
        !s)
      return s;
  }
  projected_.resize(window, d);
  tokens_.resize(window + 1, d);
  out_.resize(d);
  return Ok{};
}

const nn::Vector& WindowEncoder::forward(const nn::MatrixRM& frames) {
  run_stages(0, stage_count(), frames);
  return result();
}

void WindowEncoder::run_stages(int first, int last, const nn::MatrixRM& frames) {
  for (int stage = first; stage < last; ++stage) {
    if (stage == 0) {
      input_.forward_rows(frames, projected_);
      tokens_.row(0) = query_.transpose();
      tokens_.bottomRows(projected_.rows()) = projected_;
      tokens_ += positions_;
      continue;
    }
    const auto index = static_cast<std::size_t>((stage - 1) / 2);
    // Only the query token's output is read after the last layer: compute just that row.
    const Eigen::Index rows = index + 1 == layers_.size() ? 1 : -1;
    if ((stage - 1) % 2 == 0)
      layers_[index].forward_attention(tokens_, rows);
    else
      layers_[index].forward_feed_forward(tokens_, rows);
  }
}

const nn::Vector& WindowEncoder::result() {
  out_ = tokens_.row(0).transpose();
  return out_;
}

namespace {

class SparsebodyNetwork final : public PoseNetwork {
 public:
  Status load(const ModelFile& f) {
    const Architecture& a = f.arch;
    cadence_ = a.me_cadence;
    window_ = a.window;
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
    rows_.resize(a.window, static_cast<Eigen::Index>(kFeatureCount));
    me_ = nn::Vector::Zero(a.d_model);
    input_.resize(a.me_mapped + static_cast<int>(kFeatureCount));
    pose_.resize(kPoseValues);
    return Ok{};
  }
  void reset() override {
    lstm_.reset();
    ticks_ = 0;
    job_running_ = false;
  }
  void set_embedding_cadence(int ticks) override {
    cadence_ = ticks > 0 ? ticks : 1;
    job_running_ = false;  // a job's stages are shared out for the old cadence
  }
  int embedding_cadence() const override { return cadence_; }
  void step(const ModelWindow& window, PoseVector& out) override {
    update_embedding(window);
    ++ticks_;
    const auto mapped = mapper_.out();
    mapper_.forward(me_, input_.head(mapped));
    const FeatureFrame& x = window.newest();
    for (std::size_t k = 0; k < kFeatureCount; ++k)
      input_[mapped + static_cast<Eigen::Index>(k)] = x[k];
    head_.forward(lstm_.step(input_), pose_);
    std::copy(pose_.data(), pose_.data() + kPoseValues, out.begin());
  }

 private:
  // model/embedding_schedule.hpp: inline at stream start and at cadence 1, otherwise a
  // job over the window of tick k = N, 2N, ... whose stages are shared out over N ticks.
  void update_embedding(const ModelWindow& window) {
    if (ticks_ == 0 || cadence_ == 1) {
      window_rows(window, window_, rows_);
      me_ = encoder_.forward(rows_);
      return;
    }
    const auto slot = static_cast<int>(ticks_ % static_cast<std::uint64_t>(cadence_));
    if (slot == 0) {
      window_rows(window, window_, rows_);  // the job's window, kept until it finishes
      job_running_ = true;
    }
    if (!job_running_) return;
    const StageRange r = stages_for_slot(slot, cadence_, encoder_.stage_count());
    encoder_.run_stages(r.first, r.last, rows_);
    if (slot == cadence_ - 1) {
      me_ = encoder_.result();
      job_running_ = false;
    }
  }

  WindowEncoder encoder_;
  nn::Linear mapper_, head_;
  nn::Lstm lstm_;
  nn::MatrixRM rows_;
  nn::Vector me_, input_, pose_;
  int cadence_ = 1, window_ = 60;
  std::uint64_t ticks_ = 0;
  bool job_running_ = false;
};

class LstmNetwork final : public PoseNetwork {
 public:
  Status load(const ModelFile& f) {
    const Architecture& a = f.arch;
    if (auto s = lstm_.load(f, "sequence.lstm", static_cast<int>(kFeatureCount), a.lstm_hidden,
                            a.lstm_layers, a.lstm_warm_up);
        !s)
      return s;
    if (auto s = head_.load(f, "sequence.head", a.lstm_hidden, kPoseValues); !s) return s;
    input_.resize(static_cast<Eigen::Index>(kFeatureCount));
    pose_.resize(kPoseValues);
    return Ok{};
  }
  void reset() override { lstm_.reset(); }
  void step(const ModelWindow& window, PoseVector& out) override {
    const FeatureFrame& x = window.newest();
    for (std::size_t k = 0; k < kFeatureCount; ++k) input_[static_cast<Eigen::Index>(k)] = x[k];
    head_.forward(lstm_.step(input_), pose_);
    std::copy(pose_.data(), pose_.data() + kPoseValues, out.begin());
  }

 private:
  nn::Lstm lstm_;
  nn::Linear head_;
  nn::Vector input_, pose_;
};

class AvatarPoserNetwork final : public PoseNetwork {
 public:
  Status load(const ModelFile& f) {
    const Architecture& a = f.arch;
    window_ = a.ap_window;
    if (auto s = input_.load(f, "avatarposer.input", static_cast<int>(kFeatureCount), a.ap_d_model);
        !s)
      return s;
    layers_.resize(static_cast<std::size_t>(a.ap_layers));
    for (int k = 0; k < a.ap_layers; ++k) {
      const std::string name = "avatarposer.layers." + std::to_string(k);
      if (auto s = layers_[static_cast<std::size_t>(k)].load(
              f, name, a.ap_d_model, a.ap_heads, a.ap_ff, a.ap_window, nn::Activation::relu);
          !s)
        return s;
    }
    const int d = a.ap_d_model;
    if (auto s = global1_.load(f, "avatarposer.global_head.0", d, d); !s) return s;
    if (auto s = global2_.load(f, "avatarposer.global_head.2", d, 6); !s) return s;
    if (auto s = local1_.load(f, "avatarposer.local_head.0", d, d); !s) return s;
    if (auto s = local2_.load(f, "avatarposer.local_head.2", d, kPoseValues - 6); !s) return s;
    rows_.resize(window_, static_cast<Eigen::Index>(kFeatureCount));
    tokens_.resize(window_, d);
    last_.resize(d);
    hidden_.resize(d);
    global_.resize(6);
    local_.resize(kPoseValues - 6);
    return Ok{};
  }
  void reset() override {}
  void step(const ModelWindow& window, PoseVector& out) override {
    window_rows(window, window_, rows_);
    input_.forward_rows(rows_, tokens_);
    for (auto& layer : layers_) layer.forward(tokens_);
    last_ = tokens_.row(window_ - 1).transpose();
    global1_.forward(last_, hidden_);
    nn::activate(hidden_, nn::Activation::relu);
    global2_.forward(hidden_, global_);
    local1_.forward(last_, hidden_);
    nn::activate(hidden_, nn::Activation::relu);
    local2_.forward(hidden_, local_);
    std::copy(global_.data(), global_.data() + 6, out.begin());
    std::copy(local_.data(), local_.data() + kPoseValues - 6, out.begin() + 6);
  }

 private:
  int window_ = 40;
  nn::Linear input_, global1_, global2_, local1_, local2_;
  std::vector<nn::EncoderLayer> layers_;
  nn::MatrixRM rows_, tokens_;
  nn::Vector last_, hidden_, global_, local_;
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
  }
  return Error{"unknown model kind"};
}

}  // namespace sparsebody
