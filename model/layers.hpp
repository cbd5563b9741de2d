// Network layers for the embedded runtime, after RTNeural: small classes whose weights are
// copied in at load and never change, and whose forward passes are const and noexcept and
// write into buffers the caller sized at load (a Scratch or State per stream), so one
// loaded model serves any number of streams and a tick allocates nothing. Layouts follow
// PyTorch's state_dict so weights load by name.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/model_file.hpp"

namespace sparsebody::nn {

using MatrixRM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::VectorXf;

// Which rows (tokens) of a [tokens, d] matrix a pass computes: all by default.
struct Rows {
  Eigen::Index first = 0;
  Eigen::Index count = -1;  // -1: every row from `first` on
  Eigen::Index size(Eigen::Index total) const { return count < 0 ? total - first : count; }
};

// y = x W^T over rows, W [out, in]; see layers.cpp for why the product is tiled.
void multiply_transposed(const Eigen::Ref<const MatrixRM>& x, const MatrixRM& w,
                         Eigen::Ref<MatrixRM> y) noexcept;

// y = W x + b, W [out, in] (PyTorch's Linear).
class Linear {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int in, int out) {
    return load_named(f, prefix + ".weight", prefix + ".bias", in, out);
  }
  Status load_named(const ModelFile& f, const std::string& weight, const std::string& bias, int in,
                    int out);
  // The output rows [first, first + count) of a packed tensor [rows, in] as a layer of its own.
  Status load_slice(const ModelFile& f, const std::string& weight, const std::string& bias, int in,
                    int rows, int first, int count);
  void scale(float factor) {
    w_ *= factor;
    b_ *= factor;
  }
  int in() const { return static_cast<int>(w_.cols()); }
  int out() const { return static_cast<int>(w_.rows()); }
  std::size_t parameters() const { return static_cast<std::size_t>(w_.size() + b_.size()); }
  // Each row of x is an input; y holds as many rows as x.
  void forward_rows(const Eigen::Ref<const MatrixRM>& x, Eigen::Ref<MatrixRM> y) const noexcept;
  void forward(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> y) const noexcept;

 private:
  MatrixRM w_;
  Eigen::RowVectorXf b_;
};

// Over the last dimension, eps 1e-5 (PyTorch's default).
class LayerNorm {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int d);
  void forward_rows(Eigen::Ref<MatrixRM> x) const noexcept;

 private:
  Eigen::RowVectorXf gamma_, beta_;
};

enum class Activation { gelu, relu };
void activate_rows(Eigen::Ref<MatrixRM> x, Activation a) noexcept;
void activate(Eigen::Ref<Vector> x, Activation a) noexcept;

// PyTorch's MultiheadAttention for self-attention without a mask: packed in_proj, per-head
// scaled dot products, out_proj. The query projection carries the 1/sqrt(d_head) scale
// (folded in at load), and queries are projected only for the rows asked for.
class SelfAttention {
 public:
  struct Scratch {
    MatrixRM q, kv, scores, context;
  };
  Status load(const ModelFile& f, const std::string& prefix, int d, int heads);
  Scratch make_scratch(int tokens) const;
  // Every token serves as key and value; outputs only for the rows `queries` (out has the
  // rows of x; the others are left as they were).
  void forward(const MatrixRM& x, MatrixRM& out, Rows queries, Scratch& s) const noexcept;

 private:
  int heads_ = 1;
  Linear q_proj_, kv_proj_, out_proj_;
};

// nn.TransformerEncoderLayer, post-norm (norm_first=False):
//   x = norm1(x + self_attn(x)); x = norm2(x + linear2(act(linear1(x))))
class EncoderLayer {
 public:
  struct Scratch {
    SelfAttention::Scratch attention;
    MatrixRM attended, hidden, ffout;
  };
  Status load(const ModelFile& f, const std::string& prefix, int d, int heads, int ff,
              Activation act);
  Scratch make_scratch(int tokens) const;
  void forward(MatrixRM& x, Scratch& s) const noexcept {
    forward_attention(x, {}, s);
    forward_feed_forward(x, {}, s);
  }
  // The two halves, so a caller can spread one layer over two ticks. Only the tokens
  // `rows` are updated: enough for a last layer of which one token alone is read, and
  // exact for it, since everything after attention works row by row.
  void forward_attention(MatrixRM& x, Rows rows, Scratch& s) const noexcept;
  void forward_feed_forward(MatrixRM& x, Rows rows, Scratch& s) const noexcept;

 private:
  SelfAttention attention_;
  Linear linear1_, linear2_;
  LayerNorm norm1_, norm2_;
  Activation act_ = Activation::gelu;
  int d_ = 0, ff_ = 0;
};

// nn.LSTM (batch_first, gate order i, f, g, o), stepped one input at a time. Each layer's
// two products are one (RTNeural's layout): gates = [W_ih W_hh] [x; h] + (b_ih + b_hh),
// with h kept in the tail of the layer's [x; h] vector. A stream's first step (after
// make_state or reset) first runs `warm_up` steps on the same input from the zero state,
// as training does, so that the stream's first tick is not predicted from a cold state.
class Lstm {
 public:
  struct State {
    struct Layer {
      Vector xh, c, gates;
    };
    std::vector<Layer> layers;
    bool cold = true;
  };
  Status load(const ModelFile& f, const std::string& prefix, int in, int hidden, int layers,
              int warm_up);
  State make_state() const;
  static void reset(State& s) noexcept;
  // Returns the top layer's hidden state.
  Eigen::Ref<const Vector> step(const Eigen::Ref<const Vector>& x, State& s) const noexcept;

 private:
  void advance(const Eigen::Ref<const Vector>& x, State& s) const noexcept;

  int warm_up_ = 0, in_ = 0, hidden_ = 0;
  struct Layer {
    MatrixRM w;  // [4 hidden, width + hidden]
    Vector bias;
  };
  std::vector<Layer> layers_;
};

}  // namespace sparsebody::nn
