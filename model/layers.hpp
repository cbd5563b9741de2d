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
  // Rows of x are inputs: y = x W^T + b (y preallocated [rows, out]).
  void forward_rows(const MatrixRM& x, MatrixRM& y) const;
  void forward(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> y) const;

 private:
  MatrixRM w_;
  Eigen::RowVectorXf b_;
};

// Over the last dimension, eps 1e-5 (PyTorch's default).
class LayerNorm {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int d);
  void forward_rows(MatrixRM& x) const;

 private:
  Eigen::RowVectorXf gamma_, beta_;
};

enum class Activation { gelu, relu };
void activate(MatrixRM& x, Activation a);
void activate(Eigen::Ref<Vector> x, Activation a);

// PyTorch's MultiheadAttention for self-attention without a mask: packed in_proj, per-head
// scaled dot products, out_proj.
class SelfAttention {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int d, int heads, int tokens);
  void forward(const MatrixRM& x, MatrixRM& out);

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
  // The two halves, so a caller can spread one layer over two ticks.
  void forward_attention(MatrixRM& x);
  void forward_feed_forward(MatrixRM& x);

 private:
  SelfAttention attention_;
  Linear linear1_, linear2_;
  LayerNorm norm1_, norm2_;
  Activation act_ = Activation::gelu;
  MatrixRM attended_, hidden_, ffout_;
};

// nn.LSTM (batch_first, gate order i, f, g, o), stepped one input at a time, with its
// state kept between steps.
class Lstm {
 public:
  Status load(const ModelFile& f, const std::string& prefix, int in, int hidden, int layers);
  void reset();
  // Returns the top layer's hidden state.
  const Vector& step(const Eigen::Ref<const Vector>& x);

 private:
  struct Layer {
    MatrixRM w_ih, w_hh;
    Vector bias;
    Vector h, c, gates;
  };
  std::vector<Layer> layers_;
};

}  // namespace sparsebody::nn
