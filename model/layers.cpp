#include "model/layers.hpp"

#include <cmath>
#include <unsupported/Eigen/SpecialFunctions>

namespace sparsebody::nn {
namespace {

Status copy_into(const ModelFile& f, const std::string& name, std::vector<std::int64_t> shape,
                 float* dst) {
  auto t = f.tensor(name, std::move(shape));
  if (!t) return t.error();
  std::copy(t.value().begin(), t.value().end(), dst);
  return Ok{};
}

// GELU with the exact erf, as PyTorch's default. Eigen's array erf is vectorised (a
// rational approximation to float precision); std::erf per element cost more than all the
// encoder's matrix products together.
template <typename Array>
void gelu_in_place(Array&& a) {
  a = 0.5f * a * (1.0f + (a * 0.70710678118654752f).erf());
}

}  // namespace

Status Linear::load_named(const ModelFile& f, const std::string& weight, const std::string& bias,
                          int in, int out) {
  w_.resize(out, in);
  b_.resize(out);
  if (auto s = copy_into(f, weight, {out, in}, w_.data()); !s) return s;
  return copy_into(f, bias, {out}, b_.data());
}

void Linear::forward_rows(const MatrixRM& x, MatrixRM& y, Eigen::Index rows) const {
  if (rows < 0) {
    y.noalias() = x * w_.transpose();
    y.rowwise() += b_;
    return;
  }
  y.topRows(rows).noalias() = x.topRows(rows) * w_.transpose();
  y.topRows(rows).rowwise() += b_;
}

void Linear::forward(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> y) const {
  y.noalias() = w_ * x;
  y += b_.transpose();
}

Status LayerNorm::load(const ModelFile& f, const std::string& prefix, int d) {
  gamma_.resize(d);
  beta_.resize(d);
  if (auto s = copy_into(f, prefix + ".weight", {d}, gamma_.data()); !s) return s;
  return copy_into(f, prefix + ".bias", {d}, beta_.data());
}

void LayerNorm::forward_rows(MatrixRM& x, Eigen::Index rows) const {
  const auto d = static_cast<float>(x.cols());
  const Eigen::Index n = rows < 0 ? x.rows() : rows;
  for (Eigen::Index r = 0; r < n; ++r) {
    auto row = x.row(r);
    const float mean = row.sum() / d;
    row.array() -= mean;
    const float var = row.squaredNorm() / d;
    row *= 1.0f / std::sqrt(var + 1e-5f);
    row = row.cwiseProduct(gamma_) + beta_;
  }
}

void activate(MatrixRM& x, Activation a, Eigen::Index rows) {
  auto top = x.topRows(rows < 0 ? x.rows() : rows);
  if (a == Activation::relu) {
    top = top.cwiseMax(0.0f);
  } else {
    gelu_in_place(top.array());
  }
}

void activate(Eigen::Ref<Vector> x, Activation a) {
  if (a == Activation::relu) {
    x = x.cwiseMax(0.0f);
  } else {
    gelu_in_place(x.array());
  }
}

Status SelfAttention::load(const ModelFile& f, const std::string& prefix, int d, int heads,
                           int tokens) {
  heads_ = heads;
  if (auto s =
          in_proj_.load_named(f, prefix + ".in_proj_weight", prefix + ".in_proj_bias", d, 3 * d);
      !s)
    return s;
  if (auto s = out_proj_.load(f, prefix + ".out_proj", d, d); !s) return s;
  qkv_.resize(tokens, 3 * d);
  scores_.resize(tokens, tokens);
  context_.resize(tokens, d);
  return Ok{};
}

void SelfAttention::forward(const MatrixRM& x, MatrixRM& out, Eigen::Index query_rows) {
  const Eigen::Index t = x.rows();
  const Eigen::Index d = x.cols();
  const Eigen::Index dh = d / heads_;
  const Eigen::Index nq = query_rows < 0 ? t : query_rows;
  in_proj_.forward_rows(x, qkv_);
  const float scale = 1.0f / std::sqrt(static_cast<float>(dh));
  for (Eigen::Index h = 0; h < heads_; ++h) {
    const auto q = qkv_.block(0, h * dh, nq, dh);
    const auto k = qkv_.block(0, d + h * dh, t, dh);
    const auto v = qkv_.block(0, 2 * d + h * dh, t, dh);
    auto scores = scores_.topRows(nq);
    scores.noalias() = (q * k.transpose()) * scale;
    for (Eigen::Index r = 0; r < nq; ++r) {
      auto row = scores.row(r);
      const float m = row.maxCoeff();
      row = (row.array() - m).exp();
      row /= row.sum();
    }
    context_.block(0, h * dh, nq, dh).noalias() = scores * v;
  }
  out_proj_.forward_rows(context_, out, query_rows);
}

Status EncoderLayer::load(const ModelFile& f, const std::string& prefix, int d, int heads, int ff,
                          int tokens, Activation act) {
  act_ = act;
  if (auto s = attention_.load(f, prefix + ".self_attn", d, heads, tokens); !s) return s;
  if (auto s = linear1_.load(f, prefix + ".linear1", d, ff); !s) return s;
  if (auto s = linear2_.load(f, prefix + ".linear2", ff, d); !s) return s;
  if (auto s = norm1_.load(f, prefix + ".norm1", d); !s) return s;
  if (auto s = norm2_.load(f, prefix + ".norm2", d); !s) return s;
  attended_.resize(tokens, d);
  hidden_.resize(tokens, ff);
  ffout_.resize(tokens, d);
  return Ok{};
}

void EncoderLayer::forward_attention(MatrixRM& x, Eigen::Index rows) {
  attention_.forward(x, attended_, rows);
  const Eigen::Index n = rows < 0 ? x.rows() : rows;
  x.topRows(n) += attended_.topRows(n);
  norm1_.forward_rows(x, rows);
}

void EncoderLayer::forward_feed_forward(MatrixRM& x, Eigen::Index rows) {
  const Eigen::Index n = rows < 0 ? x.rows() : rows;
  linear1_.forward_rows(x, hidden_, rows);
  activate(hidden_, act_, rows);
  linear2_.forward_rows(hidden_, ffout_, rows);
  x.topRows(n) += ffout_.topRows(n);
  norm2_.forward_rows(x, rows);
}

Status Lstm::load(const ModelFile& f, const std::string& prefix, int in, int hidden, int layers,
                  int warm_up) {
  warm_up_ = warm_up;
  cold_ = true;
  layers_.resize(static_cast<std::size_t>(layers));
  for (int k = 0; k < layers; ++k) {
    Layer& l = layers_[static_cast<std::size_t>(k)];
    const int width = k == 0 ? in : hidden;
    const std::string n = std::to_string(k);
    l.w_ih.resize(4 * hidden, width);
    l.w_hh.resize(4 * hidden, hidden);
    Vector b_ih(4 * hidden), b_hh(4 * hidden);
    if (auto s = copy_into(f, prefix + ".weight_ih_l" + n, {4 * hidden, width}, l.w_ih.data()); !s)
      return s;
    if (auto s = copy_into(f, prefix + ".weight_hh_l" + n, {4 * hidden, hidden}, l.w_hh.data()); !s)
      return s;
    if (auto s = copy_into(f, prefix + ".bias_ih_l" + n, {4 * hidden}, b_ih.data()); !s) return s;
    if (auto s = copy_into(f, prefix + ".bias_hh_l" + n, {4 * hidden}, b_hh.data()); !s) return s;
    l.bias = b_ih + b_hh;
    l.h = Vector::Zero(hidden);
    l.c = Vector::Zero(hidden);
    l.gates.resize(4 * hidden);
  }
  return Ok{};
}

void Lstm::reset() {
  for (Layer& l : layers_) {
    l.h.setZero();
    l.c.setZero();
  }
  cold_ = true;
}

const Vector& Lstm::step(const Eigen::Ref<const Vector>& x) {
  if (cold_) {
    cold_ = false;
    for (int t = 0; t < warm_up_; ++t) advance(x);
  }
  return advance(x);
}

const Vector& Lstm::advance(const Eigen::Ref<const Vector>& x) {
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    Layer& l = layers_[k];
    const Eigen::Index n = l.h.size();
    if (k == 0) {
      l.gates.noalias() = l.w_ih * x;
    } else {
      l.gates.noalias() = l.w_ih * layers_[k - 1].h;
    }
    l.gates.noalias() += l.w_hh * l.h;
    l.gates += l.bias;
    // PyTorch's gate order: input, forget, cell, output. Eigen's vectorised logistic and
    // tanh (rational approximations, well inside the parity tolerance).
    auto g = l.gates.array();
    g.head(2 * n) = g.head(2 * n).logistic();
    g.segment(2 * n, n) = g.segment(2 * n, n).tanh();
    g.tail(n) = g.tail(n).logistic();
    l.c.array() = g.segment(n, n) * l.c.array() + g.head(n) * g.segment(2 * n, n);
    l.h.array() = g.tail(n) * l.c.array().tanh();
  }
  return layers_.back().h;
}

}  // namespace sparsebody::nn
