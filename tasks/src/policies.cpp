#include "goalbench/tasks/registry.hpp"

namespace goalbench::tasks {
namespace {

class RandomPolicy final : public Policy {
 public:
  explicit RandomPolicy(int dim) : dim_(dim) {}
  void reset(std::uint64_t seed) override { rng_.seed(seed); }
  Vector act(const Observation&) override {
    Vector a(dim_);
    for (int i = 0; i < dim_; ++i) a[i] = uniform_(rng_);
    return a;
  }

 private:
  int dim_;
  Rng rng_;
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
};

class ZeroPolicy final : public Policy {
 public:
  explicit ZeroPolicy(int dim) : dim_(dim) {}
  Vector act(const Observation&) override { return Vector::Zero(dim_); }

 private:
  int dim_;
};

}  // namespace

std::unique_ptr<Policy> make_random_policy(int action_dim) { return std::make_unique<RandomPolicy>(action_dim); }
std::unique_ptr<Policy> make_zero_policy(int action_dim) { return std::make_unique<ZeroPolicy>(action_dim); }

}  // namespace goalbench::tasks
