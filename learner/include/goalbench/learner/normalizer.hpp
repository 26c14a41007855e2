// Running mean / standard deviation normaliser with the HER baselines' clipping.
#pragma once

#include <Eigen/Core>

#include <algorithm>

namespace goalbench::learner {

class ByteWriter;
class ByteReader;

class Normalizer {
 public:
  struct Options {
    double raw_clip = 200.0;        // inputs are clipped to +-raw_clip first (clip_obs)
    double normalized_clip = 5.0;   // normalised values are clipped to +-normalized_clip (norm_clip)
    double std_floor = 0.01;        // the standard deviation is at least this (norm_eps)
  };

  Normalizer() = default;
  explicit Normalizer(int size) : Normalizer(size, Options()) {}
  Normalizer(int size, Options options);

  int size() const { return static_cast<int>(sum_.size()); }
  // Adds the rows of `samples` (one sample per row) to the statistics, clipped to +-raw_clip.
  void update(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& samples);
  // (clip(x) - mean) / std, clipped; x is one sample per column, written into `out` (same shape).
  template <typename In>
  void normalize(const Eigen::MatrixBase<In>& x, Eigen::Ref<Eigen::MatrixXf> out) const {
    for (Eigen::Index c = 0; c < x.cols(); ++c)
      for (Eigen::Index r = 0; r < x.rows(); ++r) {
        const double raw = std::clamp(static_cast<double>(x(r, c)), -options_.raw_clip, options_.raw_clip);
        out(r, c) = static_cast<float>(
            std::clamp((raw - mean_[r]) * inverse_std_[r], -options_.normalized_clip, options_.normalized_clip));
      }
  }

  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& standard_deviation() const { return std_; }
  double count() const { return count_; }

  void save(ByteWriter& out) const;
  void load(ByteReader& in);

 private:
  void recompute();
  Options options_;
  Eigen::VectorXd sum_, sum_squares_, mean_, std_, inverse_std_;
  double count_ = 0.0;
};

}  // namespace goalbench::learner
