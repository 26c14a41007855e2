#include "goalbench/learner/mlp.hpp"

#include "goalbench/learner/serialize.hpp"

#include <cmath>
#include <stdexcept>

namespace goalbench::learner {

template <typename Scalar>
Mlp<Scalar>::Mlp(std::vector<int> sizes, std::mt19937_64& rng, Init init) : sizes_(std::move(sizes)) {
  if (sizes_.size() < 2) throw std::invalid_argument("an MLP needs at least an input and an output size");
  for (int s : sizes_)
    if (s <= 0) throw std::invalid_argument("MLP layer sizes must be positive");
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    const int in = sizes_[l], out = sizes_[l + 1];
    // Glorot uniform (the HER baselines' xavier_initializer) or He normal for ReLU layers.
    Matrix w(out, in);
    if (init == Init::Xavier) {
      const double limit = std::sqrt(6.0 / (in + out));
      std::uniform_real_distribution<double> u(-limit, limit);
      for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = static_cast<Scalar>(u(rng));
    } else {
      std::normal_distribution<double> n(0.0, std::sqrt(2.0 / in));
      for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = static_cast<Scalar>(n(rng));
    }
    weights_.push_back(std::move(w));
    biases_.push_back(Vector::Zero(out));
    gradients_.weights.push_back(Matrix::Zero(out, in));
    gradients_.biases.push_back(Vector::Zero(out));
  }
}

template <typename Scalar>
const typename Mlp<Scalar>::Matrix& Mlp<Scalar>::forward(const Eigen::Ref<const Matrix>& input, Cache& cache) const {
  if (input.rows() != inputs())
    throw std::invalid_argument("MLP input has " + std::to_string(input.rows()) + " rows, expected " + std::to_string(inputs()));
  const int n = layers();
  cache.activations.resize(n + 1);
  cache.activations[0] = input;
  for (int l = 0; l < n; ++l) {
    Matrix& y = cache.activations[l + 1];
    y.resize(weights_[l].rows(), input.cols());
    y.noalias() = weights_[l] * cache.activations[l];
    y.colwise() += biases_[l];
    if (l + 1 < n) y = y.cwiseMax(Scalar(0));
  }
  return cache.activations[n];
}

template <typename Scalar>
void Mlp<Scalar>::backward(const Eigen::Ref<const Matrix>& output_gradient, Cache& cache,
                           Gradients* parameter_gradients, Matrix* input_gradient) const {
  const int n = layers();
  if (static_cast<int>(cache.activations.size()) != n + 1 || output_gradient.rows() != outputs() ||
      output_gradient.cols() != cache.activations[n].cols())
    throw std::invalid_argument("MLP backward does not match the recorded forward pass");
  cache.deltas.resize(n);
  cache.deltas[n - 1] = output_gradient;
  for (int l = n - 1; l >= 0; --l) {
    const Matrix& delta = cache.deltas[l];  // dL/d(pre-activation of layer l)
    if (parameter_gradients) {
      parameter_gradients->weights[l].noalias() += delta * cache.activations[l].transpose();
      parameter_gradients->biases[l] += delta.rowwise().sum();
    }
    if (l == 0) {
      if (input_gradient) input_gradient->noalias() = weights_[0].transpose() * delta;
      break;
    }
    Matrix& below = cache.deltas[l - 1];
    below.resize(weights_[l].cols(), delta.cols());
    below.noalias() = weights_[l].transpose() * delta;
    // ReLU: the gradient passes where the activation was positive.
    below = (cache.activations[l].array() > Scalar(0)).select(below, Scalar(0));
  }
}

template <typename Scalar>
void Mlp<Scalar>::Gradients::set_zero() {
  for (auto& g : weights) g.setZero();
  for (auto& g : biases) g.setZero();
}

template <typename Scalar>
typename Mlp<Scalar>::Gradients& Mlp<Scalar>::Gradients::operator+=(const Gradients& other) {
  if (other.weights.size() != weights.size()) throw std::invalid_argument("adding gradients of networks of different shapes");
  for (std::size_t l = 0; l < weights.size(); ++l) {
    weights[l] += other.weights[l];
    biases[l] += other.biases[l];
  }
  return *this;
}

template <typename Scalar>
std::int64_t Mlp<Scalar>::parameter_count() const {
  std::int64_t n = 0;
  for (int l = 0; l < layers(); ++l) n += weights_[l].size() + biases_[l].size();
  return n;
}

template <typename Scalar>
std::int64_t Mlp<Scalar>::forward_macs() const {
  std::int64_t n = 0;
  for (const auto& w : weights_) n += w.size();
  return n;
}

template <typename Scalar>
void Mlp<Scalar>::polyak_into(Mlp& target, Scalar polyak) const {
  if (target.sizes_ != sizes_) throw std::invalid_argument("Polyak update between networks of different shapes");
  for (int l = 0; l < layers(); ++l) {
    target.weights_[l] = polyak * target.weights_[l] + (Scalar(1) - polyak) * weights_[l];
    target.biases_[l] = polyak * target.biases_[l] + (Scalar(1) - polyak) * biases_[l];
  }
}

template <typename Scalar>
void Mlp<Scalar>::save(ByteWriter& out) const {
  out.put<std::uint32_t>(sizeof(Scalar));
  out.put<std::uint32_t>(static_cast<std::uint32_t>(sizes_.size()));
  for (int s : sizes_) out.put<std::int32_t>(s);
  for (int l = 0; l < layers(); ++l) {
    out.put_matrix(weights_[l]);
    out.put_matrix(biases_[l]);
  }
}

template <typename Scalar>
Mlp<Scalar> Mlp<Scalar>::load(ByteReader& in) {
  if (in.get<std::uint32_t>() != sizeof(Scalar)) in.fail("a network stored with another scalar type");
  const auto count = in.get<std::uint32_t>();
  if (count < 2 || count > 64) in.fail("a network with " + std::to_string(count) + " layer sizes");
  Mlp net;
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto s = in.get<std::int32_t>();
    if (s <= 0 || s > (1 << 20)) in.fail("a layer of size " + std::to_string(s));
    net.sizes_.push_back(s);
  }
  for (std::size_t l = 0; l + 1 < net.sizes_.size(); ++l) {
    Matrix w;
    Vector b;
    in.get_matrix_shaped(w, net.sizes_[l + 1], net.sizes_[l], "weight " + std::to_string(l));
    in.get_matrix_shaped(b, net.sizes_[l + 1], 1, "bias " + std::to_string(l));
    if (!w.allFinite() || !b.allFinite()) in.fail("non-finite parameters in layer " + std::to_string(l));
    net.gradients_.weights.push_back(Matrix::Zero(w.rows(), w.cols()));
    net.gradients_.biases.push_back(Vector::Zero(b.size()));
    net.weights_.push_back(std::move(w));
    net.biases_.push_back(std::move(b));
  }
  return net;
}

template <typename Scalar>
Adam<Scalar>::Adam(const Mlp<Scalar>& network, Options options) : options_(options) {
  for (const auto& w : network.weights()) {
    m_weights_.push_back(Mlp<Scalar>::Matrix::Zero(w.rows(), w.cols()));
    v_weights_.push_back(Mlp<Scalar>::Matrix::Zero(w.rows(), w.cols()));
  }
  for (const auto& b : network.biases()) {
    m_biases_.push_back(Mlp<Scalar>::Vector::Zero(b.size()));
    v_biases_.push_back(Mlp<Scalar>::Vector::Zero(b.size()));
  }
}

namespace {
template <typename Param, typename Moment>
void adam_update(Param& p, const Param& g, Moment& m, Moment& v, double b1, double b2, double step_size, double eps_hat) {
  using S = typename Param::Scalar;
  m = S(b1) * m + S(1 - b1) * g;
  v = S(b2) * v + S(1 - b2) * g.cwiseAbs2();
  p.array() -= S(step_size) * m.array() / (v.array().sqrt() + S(eps_hat));
}
}  // namespace

template <typename Scalar>
void Adam<Scalar>::step(Mlp<Scalar>& network) {
  if (network.weights().size() != m_weights_.size()) throw std::invalid_argument("Adam built for another network");
  ++steps_;
  const double t = static_cast<double>(steps_);
  const double correction1 = 1 - std::pow(options_.beta1, t), correction2 = 1 - std::pow(options_.beta2, t);
  // The bias corrections folded into the step size, as in the paper's efficient form (and TF's).
  const double step_size = options_.learning_rate * std::sqrt(correction2) / correction1;
  const double eps_hat = options_.epsilon * std::sqrt(correction2);
  for (std::size_t l = 0; l < m_weights_.size(); ++l) {
    adam_update(network.weights()[l], network.gradients().weights[l], m_weights_[l], v_weights_[l], options_.beta1,
                options_.beta2, step_size, eps_hat);
    adam_update(network.biases()[l], network.gradients().biases[l], m_biases_[l], v_biases_[l], options_.beta1,
                options_.beta2, step_size, eps_hat);
  }
}

template <typename Scalar>
void Adam<Scalar>::save(ByteWriter& out) const {
  out.put(options_);
  out.put<std::int64_t>(steps_);
  out.put<std::uint32_t>(static_cast<std::uint32_t>(m_weights_.size()));
  for (std::size_t l = 0; l < m_weights_.size(); ++l) {
    out.put_matrix(m_weights_[l]);
    out.put_matrix(v_weights_[l]);
    out.put_matrix(m_biases_[l]);
    out.put_matrix(v_biases_[l]);
  }
}

template <typename Scalar>
void Adam<Scalar>::load(ByteReader& in) {
  options_ = in.get<Options>();
  steps_ = in.get<std::int64_t>();
  if (in.get<std::uint32_t>() != m_weights_.size()) in.fail("optimiser state for a network of another depth");
  for (std::size_t l = 0; l < m_weights_.size(); ++l) {
    const std::string layer = "optimiser layer " + std::to_string(l);
    in.get_matrix_shaped(m_weights_[l], m_weights_[l].rows(), m_weights_[l].cols(), layer);
    in.get_matrix_shaped(v_weights_[l], v_weights_[l].rows(), v_weights_[l].cols(), layer);
    in.get_matrix_shaped(m_biases_[l], m_biases_[l].rows(), 1, layer);
    in.get_matrix_shaped(v_biases_[l], v_biases_[l].rows(), 1, layer);
  }
}

void ScalarAdam::step(double& parameter, double gradient) {
  ++steps;
  m = beta1 * m + (1 - beta1) * gradient;
  v = beta2 * v + (1 - beta2) * gradient * gradient;
  const double t = static_cast<double>(steps);
  const double m_hat = m / (1 - std::pow(beta1, t)), v_hat = v / (1 - std::pow(beta2, t));
  parameter -= learning_rate * m_hat / (std::sqrt(v_hat) + epsilon);
}

template class Mlp<float>;
template class Mlp<double>;
template class Adam<float>;
template class Adam<double>;

}  // namespace goalbench::learner
