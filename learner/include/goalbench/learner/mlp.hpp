// A multilayer perceptron on Eigen with a hand-written backward pass, and Adam.
//
// Samples are columns: a batch of B inputs is an (in x B) matrix, so each layer is one matrix
// product W * X, the shape Eigen's blocked kernels run fastest. Hidden layers use ReLU, the
// output layer is linear.
#pragma once

#include "goalbench/learner/enum_names.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace goalbench::learner {

class ByteWriter;
class ByteReader;

enum class Init { Xavier, He };
inline constexpr EnumName<Init> kInitNames[] = {{Init::Xavier, "xavier"}, {Init::He, "he"}};
constexpr std::span<const EnumName<Init>> enum_names(Init) { return kInitNames; }

template <typename Scalar>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  // What a forward pass keeps for the backward pass; one per concurrent use of the network.
  // Reused across calls of the same batch size without allocating.
  struct Cache {
    std::vector<Matrix> activations;  // activations[0] = input, activations[l + 1] = output of layer l
    std::vector<Matrix> deltas;       // scratch for the backward pass
  };

  // dL/d(parameters), layer by layer, shaped as the parameters.
  struct Gradients {
    std::vector<Matrix> weights;
    std::vector<Vector> biases;
    void set_zero();
    Gradients& operator+=(const Gradients& other);
  };

  Mlp() = default;
  // sizes = {inputs, hidden..., outputs}. Weights drawn from `init`, biases zero.
  Mlp(std::vector<int> sizes, std::mt19937_64& rng, Init init = Init::Xavier);

  int inputs() const { return sizes_.front(); }
  int outputs() const { return sizes_.back(); }
  const std::vector<int>& sizes() const { return sizes_; }
  int layers() const { return static_cast<int>(weights_.size()); }

  // The output for the columns of `input`; cache.activations[0] becomes a copy of the input.
  const Matrix& forward(const Eigen::Ref<const Matrix>& input, Cache& cache) const;
  // Backpropagates dL/d(output) through the pass recorded in `cache`. Adds dL/d(parameters) to
  // `parameter_gradients` when it is not null (the network's own gradients(), or a buffer of their
  // shape, so that threads can backpropagate parts of one batch at once); writes dL/d(input) when
  // `input_gradient` is not null. Skipping either saves its matrix products.
  void backward(const Eigen::Ref<const Matrix>& output_gradient, Cache& cache, Gradients* parameter_gradients,
                Matrix* input_gradient) const;

  // The gradients Adam steps on.
  Gradients& gradients() { return gradients_; }
  const Gradients& gradients() const { return gradients_; }
  void zero_gradients() { gradients_.set_zero(); }

  // Parameters, layer by layer (weight, bias).
  std::vector<Matrix>& weights() { return weights_; }
  std::vector<Vector>& biases() { return biases_; }
  const std::vector<Matrix>& weights() const { return weights_; }
  const std::vector<Vector>& biases() const { return biases_; }
  std::int64_t parameter_count() const;

  // target = polyak * target + (1 - polyak) * this, parameter by parameter.
  void polyak_into(Mlp& target, Scalar polyak) const;
  // Multiply-adds of one forward pass per sample.
  std::int64_t forward_macs() const;

  void save(ByteWriter& out) const;
  // Throws std::runtime_error (through the reader) on a truncated or inconsistent record.
  static Mlp load(ByteReader& in);

 private:
  std::vector<int> sizes_;
  std::vector<Matrix> weights_;
  std::vector<Vector> biases_;
  Gradients gradients_;
};

// Adam (Kingma and Ba) over one network's parameters.
template <typename Scalar>
class Adam {
 public:
  struct Options {
    double learning_rate = 1e-3;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double epsilon = 1e-8;
  };

  Adam() = default;
  Adam(const Mlp<Scalar>& network, Options options);
  // One step from the gradients held by `network`.
  void step(Mlp<Scalar>& network);
  std::int64_t steps() const { return steps_; }

  void save(ByteWriter& out) const;
  void load(ByteReader& in);

 private:
  Options options_;
  std::int64_t steps_ = 0;
  std::vector<typename Mlp<Scalar>::Matrix> m_weights_, v_weights_;
  std::vector<typename Mlp<Scalar>::Vector> m_biases_, v_biases_;
};

// Adam on one scalar parameter (SAC's log entropy coefficient).
struct ScalarAdam {
  double learning_rate = 1e-3, beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
  double m = 0.0, v = 0.0;
  std::int64_t steps = 0;
  void step(double& parameter, double gradient);
};

extern template class Mlp<float>;
extern template class Mlp<double>;
extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace goalbench::learner
