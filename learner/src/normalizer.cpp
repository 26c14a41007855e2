#include "goalbench/learner/normalizer.hpp"

#include "goalbench/learner/serialize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace goalbench::learner {

Normalizer::Normalizer(int size, Options options)
    : options_(options),
      sum_(Eigen::VectorXd::Zero(size)),
      sum_squares_(Eigen::VectorXd::Zero(size)),
      mean_(Eigen::VectorXd::Zero(size)),
      std_(Eigen::VectorXd::Ones(size)),
      inverse_std_(Eigen::VectorXd::Ones(size)) {
  if (size <= 0) throw std::invalid_argument("a normaliser needs a positive size");
}

void Normalizer::update(
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& samples) {
  if (samples.cols() != size())
    throw std::invalid_argument("normaliser of size " + std::to_string(size()) + " given samples of size " +
                                std::to_string(samples.cols()));
  for (Eigen::Index r = 0; r < samples.rows(); ++r)
    for (Eigen::Index c = 0; c < samples.cols(); ++c) {
      const double x = std::clamp(samples(r, c), -options_.raw_clip, options_.raw_clip);
      sum_[c] += x;
      sum_squares_[c] += x * x;
    }
  count_ += static_cast<double>(samples.rows());
  recompute();
}

void Normalizer::recompute() {
  if (count_ <= 0) return;
  mean_ = sum_ / count_;
  const double floor2 = options_.std_floor * options_.std_floor;
  for (Eigen::Index i = 0; i < mean_.size(); ++i) {
    std_[i] = std::sqrt(std::max(floor2, sum_squares_[i] / count_ - mean_[i] * mean_[i]));
    inverse_std_[i] = 1.0 / std_[i];
  }
}

void Normalizer::save(ByteWriter& out) const {
  out.put(options_);
  out.put(count_);
  out.put_matrix(sum_);
  out.put_matrix(sum_squares_);
}

void Normalizer::load(ByteReader& in) {
  options_ = in.get<Options>();
  count_ = in.get<double>();
  const Eigen::Index n = sum_.size();
  in.get_matrix_shaped(sum_, n, 1, "normaliser sums");
  in.get_matrix_shaped(sum_squares_, n, 1, "normaliser sums of squares");
  if (!(count_ >= 0) || !sum_.allFinite() || !sum_squares_.allFinite()) in.fail("normaliser statistics not finite");
  mean_ = Eigen::VectorXd::Zero(n);
  std_ = Eigen::VectorXd::Ones(n);
  inverse_std_ = Eigen::VectorXd::Ones(n);
  recompute();
}

}  // namespace goalbench::learner
