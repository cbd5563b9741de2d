// Network layers for the embedded runtime, after RTNeural: small classes, weights copied
// in and every buffer sized at load, forward passes that allocate nothing (Eigen products
// into preallocated matrices with noalias; Eigen's blocking buffers for these sizes live on
// the stack). Layouts follow PyTorch's state_dict so weights load by name.
#pragma once

#include <Eigen/Core>
#include <string>

#include "model/model_file.hpp"

namespace sparsebody::nn {

using MatrixRM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::VectorXf;

// y = W x + b, W [out, in] (PyTorch's Linear).
class Linear {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int in, int out) {
    return load_named(f, prefix + ".weight", prefix + ".bias", in, out);
  }
  Status load_named(const ModelFile& f, const std::string& weight, const std::string& bias, int in,
                    int out);
  int in() const { return static_cast<int>(w_.cols()); }
  int out() const { return static_cast<int>(w_.rows()); }
  // Rows of x are inputs: y = x W^T + b (y preallocated [rows, out]); with `rows` >= 0
  // only the first `rows` rows.
  void forward_rows(const MatrixRM& x, MatrixRM& y, Eigen::Index rows = -1) const;
  void forward(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> y) const;

 private:
  MatrixRM w_;
  Eigen::RowVectorXf b_;
};

// Over the last dimension, eps 1e-5 (PyTorch's default).
class LayerNorm {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int d);
  void forward_rows(MatrixRM& x, Eigen::Index rows = -1) const;

 private:
  Eigen::RowVectorXf gamma_, beta_;
};

enum class Activation { gelu, relu };
// With `rows` >= 0 only the first `rows` rows.
void activate(MatrixRM& x, Activation a, Eigen::Index rows = -1);
void activate(Eigen::Ref<Vector> x, Activation a);

// PyTorch's MultiheadAttention for self-attention without a mask: packed in_proj, per-head
// scaled dot products, out_proj.
class SelfAttention {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int d, int heads, int tokens);
  // With `query_rows` >= 0 only the first query_rows tokens' outputs are computed (every
  // token still serves as key and value).
  void forward(const MatrixRM& x, MatrixRM& out, Eigen::Index query_rows = -1);

 private:
  int heads_ = 1;
  Linear in_proj_, out_proj_;
  MatrixRM qkv_, scores_, context_;
};

// nn.TransformerEncoderLayer, post-norm (norm_first=False):
//   x = norm1(x + self_attn(x)); x = norm2(x + linear2(act(linear1(x))))
class EncoderLayer {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int d, int heads, int ff, int tokens,
              Activation act);
  void forward(MatrixRM& x) {
    forward_attention(x);
    forward_feed_forward(x);
  }
  // The two halves, so a caller can spread one layer over two ticks. With `rows` >= 0 only
  // the first `rows` tokens are updated: enough for a last layer whose query token alone
  // is read, and exact for it, since everything after attention works row by row.
  void forward_attention(MatrixRM& x, Eigen::Index rows = -1);
  void forward_feed_forward(MatrixRM& x, Eigen::Index rows = -1);

 private:
  SelfAttention attention_;
  Linear linear1_, linear2_;
  LayerNorm norm1_, norm2_;
  Activation act_ = Activation::gelu;
  MatrixRM attended_, hidden_, ffout_;
};

// nn.LSTM (batch_first, gate order i, f, g, o), stepped one input at a time, with its
// state kept between steps. A stream's first step (after load or reset) first runs
// `warm_up` steps on the same input from the zero state, as training does, so that the
// stream's first tick is not predicted from a cold state.
class Lstm {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int in, int hidden, int layers,
              int warm_up);
  void reset();
  // Returns the top layer's hidden state.
  const Vector& step(const Eigen::Ref<const Vector>& x);

 private:
  const Vector& advance(const Eigen::Ref<const Vector>& x);

  int warm_up_ = 0;
  bool cold_ = true;
  struct Layer {
    MatrixRM w_ih, w_hh;
    Vector bias;
    Vector h, c, gates;
  };
  std::vector<Layer> layers_;
};

}  // namespace sparsebody::nn
