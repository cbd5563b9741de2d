#include "model/layers.hpp"

#include <algorithm>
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

// Eigen's matrix product packs its operands into blocks of at most depth x rows and
// depth x columns values. For sizes known only at run time it puts those blocks on the
// stack up to EIGEN_STACK_ALLOCATION_LIMIT (128 KiB) and calls malloc above it: a
// [40, 256] x [256, 512] product of AvatarPoser packs 512 KiB. Tiling depth and output
// columns bounds every block by the tile, whatever block sizes Eigen's cache heuristics
// pick (they never exceed the operands): 128 x 128 floats is 64 KiB, and the left block is
// at most 128 x rows floats (rows <= 61 tokens here: 31 KiB).
constexpr Eigen::Index kDepthTile = 128;
constexpr Eigen::Index kColumnTile = 128;

}  // namespace

void multiply_transposed(const Eigen::Ref<const MatrixRM>& x, const MatrixRM& w,
                         Eigen::Ref<MatrixRM> y) noexcept {
  const Eigen::Index depth = w.cols();
  const Eigen::Index outs = w.rows();
  for (Eigen::Index c = 0; c < outs; c += kColumnTile) {
    const Eigen::Index nc = std::min(kColumnTile, outs - c);
    for (Eigen::Index k = 0; k < depth; k += kDepthTile) {
      const Eigen::Index kc = std::min(kDepthTile, depth - k);
      const auto lhs = x.middleCols(k, kc);
      const auto rhs = w.block(c, k, nc, kc).transpose();
      if (k == 0)
        y.middleCols(c, nc).noalias() = lhs * rhs;
      else
        y.middleCols(c, nc).noalias() += lhs * rhs;
    }
  }
}

Status Linear::load_named(const ModelFile& f, const std::string& weight, const std::string& bias,
                          int in, int out) {
  return load_slice(f, weight, bias, in, out, 0, out);
}

Status Linear::load_slice(const ModelFile& f, const std::string& weight, const std::string& bias,
                          int in, int rows, int first, int count) {
  MatrixRM w(rows, in);
  Eigen::RowVectorXf b(rows);
  if (auto s = copy_into(f, weight, {rows, in}, w.data()); !s) return s;
  if (auto s = copy_into(f, bias, {rows}, b.data()); !s) return s;
  w_ = w.middleRows(first, count);
  b_ = b.segment(first, count);
  return Ok{};
}

void Linear::forward_rows(const Eigen::Ref<const MatrixRM>& x,
                          Eigen::Ref<MatrixRM> y) const noexcept {
  multiply_transposed(x, w_, y);
  y.rowwise() += b_;
}

void Linear::forward(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> y) const noexcept {
  y.noalias() = w_ * x;
  y += b_.transpose();
}

Status LayerNorm::load(const ModelFile& f, const std::string& prefix, int d) {
  gamma_.resize(d);
  beta_.resize(d);
  if (auto s = copy_into(f, prefix + ".weight", {d}, gamma_.data()); !s) return s;
  return copy_into(f, prefix + ".bias", {d}, beta_.data());
}

void LayerNorm::forward_rows(Eigen::Ref<MatrixRM> x) const noexcept {
  const auto d = static_cast<float>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    auto row = x.row(r);
    const float mean = row.sum() / d;
    row.array() -= mean;
    const float var = row.squaredNorm() / d;
    row *= 1.0f / std::sqrt(var + 1e-5f);
    row = row.cwiseProduct(gamma_) + beta_;
  }
}

void activate_rows(Eigen::Ref<MatrixRM> x, Activation a) noexcept {
  if (a == Activation::relu) {
    x = x.cwiseMax(0.0f);
  } else {
    gelu_in_place(x.array());
  }
}

void activate(Eigen::Ref<Vector> x, Activation a) noexcept {
  if (a == Activation::relu) {
    x = x.cwiseMax(0.0f);
  } else {
    gelu_in_place(x.array());
  }
}

Status SelfAttention::load(const ModelFile& f, const std::string& prefix, int d, int heads) {
  heads_ = heads;
  const std::string w = prefix + ".in_proj_weight";
  const std::string b = prefix + ".in_proj_bias";
  if (auto s = q_proj_.load_slice(f, w, b, d, 3 * d, 0, d); !s) return s;
  if (auto s = kv_proj_.load_slice(f, w, b, d, 3 * d, d, 2 * d); !s) return s;
  // softmax(q k^T / sqrt(d_head)) = softmax((q / sqrt(d_head)) k^T): one scale at load
  // instead of a scaled product (which Eigen evaluates into a temporary) per head per tick.
  q_proj_.scale(1.0f / std::sqrt(static_cast<float>(d / heads)));
  return out_proj_.load(f, prefix + ".out_proj", d, d);
}

SelfAttention::Scratch SelfAttention::make_scratch(int tokens) const {
  const int d = out_proj_.out();
  Scratch s;
  s.q.resize(tokens, d);
  s.kv.resize(tokens, 2 * d);
  s.scores.resize(tokens, tokens);
  s.context.resize(tokens, d);
  return s;
}

void SelfAttention::forward(const MatrixRM& x, MatrixRM& out, Rows queries,
                            Scratch& s) const noexcept {
  const Eigen::Index t = x.rows();
  const Eigen::Index d = x.cols();
  const Eigen::Index dh = d / heads_;
  const Eigen::Index r0 = queries.first;
  const Eigen::Index nq = queries.size(t);
  kv_proj_.forward_rows(x, s.kv);
  q_proj_.forward_rows(x.middleRows(r0, nq), s.q.topRows(nq));
  for (Eigen::Index h = 0; h < heads_; ++h) {
    const auto q = s.q.block(0, h * dh, nq, dh);
    const auto k = s.kv.block(0, h * dh, t, dh);
    const auto v = s.kv.block(0, d + h * dh, t, dh);
    auto scores = s.scores.topRows(nq);
    scores.noalias() = q * k.transpose();
    for (Eigen::Index r = 0; r < nq; ++r) {
      auto row = scores.row(r);
      const float m = row.maxCoeff();
      row = (row.array() - m).exp();
      row /= row.sum();
    }
    s.context.block(0, h * dh, nq, dh).noalias() = scores * v;
  }
  out_proj_.forward_rows(s.context.topRows(nq), out.middleRows(r0, nq));
}

Status EncoderLayer::load(const ModelFile& f, const std::string& prefix, int d, int heads, int ff,
                          Activation act) {
  act_ = act;
  d_ = d;
  ff_ = ff;
  if (auto s = attention_.load(f, prefix + ".self_attn", d, heads); !s) return s;
  if (auto s = linear1_.load(f, prefix + ".linear1", d, ff); !s) return s;
  if (auto s = linear2_.load(f, prefix + ".linear2", ff, d); !s) return s;
  if (auto s = norm1_.load(f, prefix + ".norm1", d); !s) return s;
  return norm2_.load(f, prefix + ".norm2", d);
}

EncoderLayer::Scratch EncoderLayer::make_scratch(int tokens) const {
  Scratch s;
  s.attention = attention_.make_scratch(tokens);
  s.attended.resize(tokens, d_);
  s.hidden.resize(tokens, ff_);
  s.ffout.resize(tokens, d_);
  return s;
}

void EncoderLayer::forward_attention(MatrixRM& x, Rows rows, Scratch& s) const noexcept {
  attention_.forward(x, s.attended, rows, s.attention);
  const Eigen::Index n = rows.size(x.rows());
  auto block = x.middleRows(rows.first, n);
  block += s.attended.middleRows(rows.first, n);
  norm1_.forward_rows(block);
}

void EncoderLayer::forward_feed_forward(MatrixRM& x, Rows rows, Scratch& s) const noexcept {
  const Eigen::Index n = rows.size(x.rows());
  auto block = x.middleRows(rows.first, n);
  auto hidden = s.hidden.topRows(n);
  auto ffout = s.ffout.topRows(n);
  linear1_.forward_rows(block, hidden);
  activate_rows(hidden, act_);
  linear2_.forward_rows(hidden, ffout);
  block += ffout;
  norm2_.forward_rows(block);
}

Status Lstm::load(const ModelFile& f, const std::string& prefix, int in, int hidden, int layers,
                  int warm_up) {
  warm_up_ = warm_up;
  in_ = in;
  hidden_ = hidden;
  layers_.resize(static_cast<std::size_t>(layers));
  for (int k = 0; k < layers; ++k) {
    Layer& l = layers_[static_cast<std::size_t>(k)];
    const int width = k == 0 ? in : hidden;
    const std::string n = std::to_string(k);
    MatrixRM w_ih(4 * hidden, width), w_hh(4 * hidden, hidden);
    Vector b_ih(4 * hidden), b_hh(4 * hidden);
    if (auto s = copy_into(f, prefix + ".weight_ih_l" + n, {4 * hidden, width}, w_ih.data()); !s)
      return s;
    if (auto s = copy_into(f, prefix + ".weight_hh_l" + n, {4 * hidden, hidden}, w_hh.data()); !s)
      return s;
    if (auto s = copy_into(f, prefix + ".bias_ih_l" + n, {4 * hidden}, b_ih.data()); !s) return s;
    if (auto s = copy_into(f, prefix + ".bias_hh_l" + n, {4 * hidden}, b_hh.data()); !s) return s;
    l.w.resize(4 * hidden, width + hidden);
    l.w << w_ih, w_hh;
    l.bias = b_ih + b_hh;
  }
  return Ok{};
}

Lstm::State Lstm::make_state() const {
  State s;
  s.layers.resize(layers_.size());
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    s.layers[k].xh = Vector::Zero(layers_[k].w.cols());
    s.layers[k].c = Vector::Zero(hidden_);
    s.layers[k].gates.resize(4 * hidden_);
  }
  return s;
}

void Lstm::reset(State& s) noexcept {
  for (State::Layer& l : s.layers) {
    l.xh.setZero();
    l.c.setZero();
  }
  s.cold = true;
}

Eigen::Ref<const Vector> Lstm::step(const Eigen::Ref<const Vector>& x, State& s) const noexcept {
  if (s.cold) {
    s.cold = false;
    for (int t = 0; t < warm_up_; ++t) advance(x, s);
  }
  advance(x, s);
  return s.layers.back().xh.tail(hidden_);
}

void Lstm::advance(const Eigen::Ref<const Vector>& x, State& s) const noexcept {
  const Eigen::Index n = hidden_;
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    State::Layer& l = s.layers[k];
    const Eigen::Index width = l.xh.size() - n;
    if (k == 0)
      l.xh.head(width) = x;
    else
      l.xh.head(width) = s.layers[k - 1].xh.tail(n);
    l.gates.noalias() = layers_[k].w * l.xh;
    l.gates += layers_[k].bias;
    // PyTorch's gate order: input, forget, cell, output. Eigen's vectorised logistic and
    // tanh (rational approximations, well inside the parity tolerance).
    auto g = l.gates.array();
    g.head(2 * n) = g.head(2 * n).logistic();
    g.segment(2 * n, n) = g.segment(2 * n, n).tanh();
    g.tail(n) = g.tail(n).logistic();
    l.c.array() = g.segment(n, n) * l.c.array() + g.head(n) * g.segment(2 * n, n);
    l.xh.tail(n).array() = g.tail(n) * l.c.array().tanh();
  }
}

}  // namespace sparsebody::nn
