// SAC, read top to bottom like the algorithm: update() is the critic step, the actor step and the
// entropy step of Haarnoja et al. (2018), "Soft Actor-Critic Algorithms and Applications".
#include "goalbench/learner/sac.hpp"

#include "goalbench/learner/serialize.hpp"
#include "work_pair.hpp"

#include <malloc.h>

#include <algorithm>
#include <mutex>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace goalbench::learner {
namespace {

// glibc trims the heap top back to the OS after Eigen frees its packing buffers, so products
// 240-300 wide re-fault their pages on every call and run 4x slower; a 64 MiB top pad keeps them.
void keep_heap_top_once() {
  static std::once_flag once;
  std::call_once(once, [] { mallopt(M_TOP_PAD, 64 << 20); });
}

std::vector<int> layer_sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}

constexpr float kHalfLog2Pi = 0.91893853320467274f;
constexpr float kLog2 = 0.69314718055994531f;

// log(1 - tanh(u)^2) without cancellation: 2 (log 2 - u - softplus(-2u)).
inline float log_one_minus_tanh2(float u) {
  const float x = -2.0f * u;
  const float softplus = x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
  return 2.0f * (kLog2 - u - softplus);
}

// min(Q_1, Q_2) for the columns of `critic_in`.
Eigen::VectorXf min_q(const Mlp<float>& q1, const Mlp<float>& q2, const Eigen::MatrixXf& critic_in) {
  Mlp<float>::Cache cache;
  const Eigen::RowVectorXf v1 = q1.forward(critic_in, cache);
  const Eigen::RowVectorXf v2 = q2.forward(critic_in, cache);
  return v1.cwiseMin(v2).transpose();
}

}  // namespace

TransitionBatch random_transition_batch(const SacDimensions& dims, int batch_size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto uniform = [&] { return u(rng); };
  TransitionBatch b;
  b.observations = Eigen::MatrixXf::NullaryExpr(dims.observation, batch_size, uniform);
  b.next_observations = Eigen::MatrixXf::NullaryExpr(dims.observation, batch_size, uniform);
  b.actions = Eigen::MatrixXf::NullaryExpr(dims.action, batch_size, uniform);
  b.goals = RowMatrix::NullaryExpr(batch_size, dims.goal, [&] { return static_cast<double>(uniform()); });
  b.next_achieved_goals = b.goals;
  b.rewards = -Eigen::VectorXd::Ones(batch_size);
  b.terminals = Eigen::VectorXd::Zero(batch_size);
  return b;
}

Sac::~Sac() = default;

Sac::Sac(SacDimensions dims, SacOptions options, std::uint64_t seed)
    : dims_(dims), options_(std::move(options)), rng_(seed) {
  keep_heap_top_once();
  if (dims.observation <= 0 || dims.goal <= 0 || dims.action <= 0) throw std::invalid_argument("SAC dimensions must be positive");
  if (!(options_.gamma > 0 && options_.gamma < 1)) throw std::invalid_argument("gamma must be in (0, 1)");
  if (!(options_.polyak >= 0 && options_.polyak < 1)) throw std::invalid_argument("polyak must be in [0, 1)");
  if (!(options_.action_l2 >= 0) || !std::isfinite(options_.action_l2)) throw std::invalid_argument("action_l2 must be >= 0");
  if (!(options_.initial_entropy_coef > 0)) throw std::invalid_argument("the entropy coefficient must be positive");
  const int in = dims.observation + dims.goal;
  actor_ = Mlp<float>(layer_sizes(in, options_.hidden, 2 * dims.action), rng_, options_.init);
  q1_ = Mlp<float>(layer_sizes(in + dims.action, options_.hidden, 1), rng_, options_.init);
  q2_ = Mlp<float>(layer_sizes(in + dims.action, options_.hidden, 1), rng_, options_.init);
  q1_target_ = q1_;
  q2_target_ = q2_;
  actor_optimizer_ = Adam<float>(actor_, {options_.actor_learning_rate});
  q1_optimizer_ = Adam<float>(q1_, {options_.critic_learning_rate});
  q2_optimizer_ = Adam<float>(q2_, {options_.critic_learning_rate});
  log_entropy_coef_ = std::log(options_.initial_entropy_coef);
  entropy_optimizer_.learning_rate = options_.entropy_learning_rate;
  observation_normalizer_ = Normalizer(dims.observation);
  goal_normalizer_ = Normalizer(dims.goal);
  if (!options_.target_entropy) options_.target_entropy = -static_cast<double>(dims.action);
}

double Sac::entropy_coef() const { return std::exp(log_entropy_coef_); }

void Sac::actor_input(const Eigen::Ref<const Matrix>& observations, const RowMatrix& goals, Matrix& out) const {
  const Eigen::Index n = observations.cols();
  out.resize(dims_.observation + dims_.goal, n);
  observation_normalizer_.normalize(observations, out.topRows(dims_.observation));
  goal_normalizer_.normalize(goals.transpose(), out.bottomRows(dims_.goal));
}

void Sac::draw_noise(Matrix& noise, Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  noise.resize(rows, cols);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = normal(rng);
}

void Sac::sample_policy(const Matrix& actor_output, std::mt19937_64* rng, PolicySample& out) const {
  const int A = dims_.action;
  const Eigen::Index n = actor_output.cols();
  const auto mean = actor_output.topRows(A);
  if (!rng) {
    out.action = mean.array().tanh();
    return;
  }
  draw_noise(out.noise, A, n, *rng);
  squash(actor_output, out);
}

// log_std squashed into [min, max] smoothly (CleanRL's and SpinningUp's form); a = tanh(mean + std * noise).
void Sac::squash(const Matrix& actor_output, PolicySample& out) const {
  const int A = dims_.action;
  const Eigen::Index n = actor_output.cols();
  const auto mean = actor_output.topRows(A);
  const float lo = static_cast<float>(options_.log_std_min), hi = static_cast<float>(options_.log_std_max);
  out.log_std = (lo + 0.5f * (hi - lo) * (actor_output.bottomRows(A).array().tanh() + 1.0f)).matrix();
  out.std = out.log_std.array().exp();
  const Matrix u = mean + out.std.cwiseProduct(out.noise);
  out.action = u.array().tanh();
  // log N(u; mean, std) - sum log(1 - tanh(u)^2): the change of variables through tanh.
  out.log_prob.resize(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    float lp = 0;
    for (int i = 0; i < A; ++i)
      lp += -0.5f * out.noise(i, c) * out.noise(i, c) - out.log_std(i, c) - kHalfLog2Pi - log_one_minus_tanh2(u(i, c));
    out.log_prob[c] = lp;
  }
}

const Sac::Matrix& Sac::act(const Eigen::Ref<const RowMatrix>& observations, const Eigen::Ref<const RowMatrix>& goals,
                            bool deterministic, std::mt19937_64& rng, ActingScratch& scratch) const {
  if (observations.cols() != dims_.observation || goals.cols() != dims_.goal || observations.rows() != goals.rows())
    throw std::invalid_argument("act(): observations and goals do not match the agent's dimensions");
  scratch.input.resize(dims_.observation + dims_.goal, observations.rows());
  // Observations in single precision, as the replay buffer stores them for training.
  observation_normalizer_.normalize(observations.transpose().cast<float>(), scratch.input.topRows(dims_.observation));
  goal_normalizer_.normalize(goals.transpose(), scratch.input.bottomRows(dims_.goal));
  sample_policy(actor_.forward(scratch.input, scratch.cache), deterministic ? nullptr : &rng, scratch.sample);
  return scratch.sample.action;
}

Sac::Matrix Sac::mean_actions(const Eigen::Ref<const Matrix>& observations, const RowMatrix& goals) const {
  Matrix in;
  actor_input(observations, goals, in);
  Mlp<float>::Cache cache;
  PolicySample mean;
  sample_policy(actor_.forward(in, cache), nullptr, mean);
  return mean.action;
}

Sac::Matrix Sac::critic_input_at_mean_action(const RowMatrix& observations, const RowMatrix& goals) const {
  if (observations.cols() != dims_.observation || goals.cols() != dims_.goal || observations.rows() != goals.rows())
    throw std::invalid_argument("value(): observations and goals do not match the agent's dimensions");
  const Matrix obs = observations.transpose().cast<float>();
  Matrix in;
  actor_input(obs, goals, in);
  Mlp<float>::Cache cache;
  PolicySample mean;
  sample_policy(actor_.forward(in, cache), nullptr, mean);
  Matrix critic_in(in.rows() + dims_.action, in.cols());
  critic_in << in, mean.action;
  return critic_in;
}

Eigen::VectorXf Sac::value(const RowMatrix& observations, const RowMatrix& goals, ValueSource source) const {
  const Matrix critic_in = critic_input_at_mean_action(observations, goals);
  return source == ValueSource::Target ? min_q(q1_target_, q2_target_, critic_in) : min_q(q1_, q2_, critic_in);
}

std::pair<Eigen::VectorXf, Eigen::VectorXf> Sac::values(const RowMatrix& observations, const RowMatrix& goals,
                                                        ValueSource source, const CriticSnapshot& snapshot) const {
  if (snapshot.q1.sizes() != q1_.sizes() || snapshot.q2.sizes() != q2_.sizes())
    throw std::invalid_argument("values(): a snapshot of critics of other layer sizes");
  const Matrix critic_in = critic_input_at_mean_action(observations, goals);
  Eigen::VectorXf now = source == ValueSource::Target ? min_q(q1_target_, q2_target_, critic_in) : min_q(q1_, q2_, critic_in);
  Eigen::VectorXf then = min_q(snapshot.q1, snapshot.q2, critic_in);
  return {std::move(now), std::move(then)};
}

CriticSnapshot Sac::snapshot(ValueSource source) const {
  if (source == ValueSource::Target) return {q1_target_, q2_target_};
  return {q1_, q2_};
}

void Sac::both(const std::function<void()>& first, const std::function<void()>& second) {
  if (!options_.parallel_update) {
    first();
    second();
    return;
  }
  if (!pair_) pair_ = std::make_unique<WorkPair>();
  pair_->run(first, second);
}

void Sac::on_shards(Eigen::Index batch_size, const std::function<void(Shard&)>& f) {
  Shard* h = scratch_.shards;
  h[0].begin = 0;
  h[0].size = (batch_size + 1) / 2;
  h[1].begin = h[0].size;
  h[1].size = batch_size - h[0].size;
  if (h[1].size == 0) {
    f(h[0]);
    return;
  }
  both([&] { f(h[0]); }, [&] { f(h[1]); });
}

namespace {

// into = the shards' gradients summed, in a fixed order.
void sum_shards(Mlp<float>::Gradients& into, const Mlp<float>::Gradients& first, const Mlp<float>::Gradients& second,
                bool second_used) {
  into = first;
  if (second_used) into += second;
}

// A shard's gradient buffer, zeroed (shaped like the network's own on first use).
void zeroed_like(Mlp<float>::Gradients& buffer, const Mlp<float>& network) {
  if (buffer.weights.size() != network.gradients().weights.size()) buffer = network.gradients();
  buffer.set_zero();
}

}  // namespace

void Sac::actor_shard(const Matrix& actor_in, const Matrix& noise, float alpha, bool gradient, Shard& h) const {
  const int A = dims_.action;
  const Eigen::Index n = h.size;
  const float inv_b = 1.0f / static_cast<float>(actor_in.cols());
  const auto in = actor_in.middleCols(h.begin, n);
  const Matrix& actor_out = actor_.forward(in, h.actor_cache);
  PolicySample& p = h.sample;
  p.noise = noise.middleCols(h.begin, n);
  squash(actor_out, p);
  h.critic_in_policy.resize(in.rows() + A, n);
  h.critic_in_policy << in, p.action;
  const auto q1_pi = q1_.forward(h.critic_in_policy, h.q1_policy_cache).row(0);
  const auto q2_pi = q2_.forward(h.critic_in_policy, h.q2_policy_cache).row(0);
  // dL/dQ = -1/B on whichever critic is the smaller for that sample.
  Eigen::RowVectorXf grad_q1(n), grad_q2(n);
  const float l2 = static_cast<float>(options_.action_l2) / static_cast<float>(A);
  h.actor_loss = h.log_prob = 0;
  for (Eigen::Index b = 0; b < n; ++b) {
    const bool first = q1_pi[b] <= q2_pi[b];
    grad_q1[b] = first ? -inv_b : 0.0f;
    grad_q2[b] = first ? 0.0f : -inv_b;
    h.actor_loss += alpha * p.log_prob[b] - std::min(q1_pi[b], q2_pi[b]) + l2 * p.action.col(b).squaredNorm();
    h.log_prob += p.log_prob[b];
  }
  if (!gradient) return;
  q1_.backward(grad_q1, h.q1_policy_cache, nullptr, &h.input_gradient_1);
  q2_.backward(grad_q2, h.q2_policy_cache, nullptr, &h.input_gradient_2);
  const Eigen::Index action_row = in.rows();
  const Matrix grad_action = h.input_gradient_1.middleRows(action_row, A) + h.input_gradient_2.middleRows(action_row, A) +
                             (2.0f * l2 * inv_b) * p.action;
  // Through tanh: da/du = 1 - a^2; d(log pi)/du = 2 a (from -log(1 - tanh(u)^2)); u = mean + std * noise.
  const Matrix grad_u = (grad_action.array() * (1.0f - p.action.array().square()) + (alpha * inv_b * 2.0f) * p.action.array()).matrix();
  const float half_range = 0.5f * static_cast<float>(options_.log_std_max - options_.log_std_min);
  // d(log pi)/d(log_std) = -1 with the noise held fixed; log_std = lo + half_range (tanh(pre) + 1).
  const Matrix grad_log_std = (grad_u.array() * p.std.array() * p.noise.array() - alpha * inv_b).matrix();
  const auto pre_log_std = actor_out.bottomRows(A).array().tanh();
  Matrix grad_out(2 * A, n);
  grad_out.topRows(A) = grad_u;
  grad_out.bottomRows(A) = (grad_log_std.array() * half_range * (1.0f - pre_log_std.square())).matrix();
  zeroed_like(h.actor_gradients, actor_);
  actor_.backward(grad_out, h.actor_cache, &h.actor_gradients, nullptr);
}

double Sac::actor_loss(const Matrix& actor_in, const Matrix& noise, bool gradient, double* mean_log_prob) {
  const Eigen::Index B = actor_in.cols();
  const float alpha = static_cast<float>(entropy_coef());
  on_shards(B, [&](Shard& h) { actor_shard(actor_in, noise, alpha, gradient, h); });
  const Shard* h = scratch_.shards;
  if (gradient) sum_shards(actor_.gradients(), h[0].actor_gradients, h[1].actor_gradients, h[1].size > 0);
  if (mean_log_prob) *mean_log_prob = (h[0].log_prob + h[1].log_prob) / static_cast<double>(B);
  return (h[0].actor_loss + h[1].actor_loss) / static_cast<double>(B);
}

double Sac::actor_objective(const TransitionBatch& batch, const Matrix& noise, bool gradient) {
  if (noise.rows() != dims_.action || noise.cols() != batch.observations.cols())
    throw std::invalid_argument("actor_objective(): the noise must be action_dim x batch size");
  Matrix in;
  actor_input(batch.observations, batch.goals, in);
  return actor_loss(in, noise, gradient, nullptr);
}

void Sac::critic_shard(const TransitionBatch& batch, float alpha, Shard& h) const {
  const int A = dims_.action;
  const Eigen::Index n = h.size;
  const float inv_b = 1.0f / static_cast<float>(batch.observations.cols());
  const float gamma = static_cast<float>(options_.gamma);
  const float clip_low = static_cast<float>(-1.0 / (1.0 - options_.gamma));
  const UpdateScratch& s = scratch_;

  // TD target: y = r + gamma (1 - done) (min_i Q'_i(s', a') - alpha log pi(a'|s')), a' ~ pi(s').
  const auto next_in = s.actor_in_next.middleCols(h.begin, n);
  h.next_sample.noise = s.next_noise.middleCols(h.begin, n);
  squash(actor_.forward(next_in, h.actor_next_cache), h.next_sample);
  h.critic_in_next.resize(next_in.rows() + A, n);
  h.critic_in_next << next_in, h.next_sample.action;
  const auto q1_next = q1_target_.forward(h.critic_in_next, h.q1_target_cache).row(0);
  const auto q2_next = q2_target_.forward(h.critic_in_next, h.q2_target_cache).row(0);
  Eigen::RowVectorXf& y = h.target;
  y.resize(n);
  for (Eigen::Index b = 0; b < n; ++b) {
    const Eigen::Index i = h.begin + b;
    const float soft_next = std::min(q1_next[b], q2_next[b]) - alpha * h.next_sample.log_prob[b];
    y[b] = static_cast<float>(batch.rewards[i]) + gamma * (1.0f - static_cast<float>(batch.terminals[i])) * soft_next;
    if (options_.clip_target) y[b] = std::clamp(y[b], clip_low, 0.0f);
  }

  // Gradients of 0.5 * mean (Q_i(s, a) - y)^2 for each critic.
  const auto critic_in = s.critic_in.middleCols(h.begin, n);
  auto critic = [&](const Mlp<float>& q, Mlp<float>::Cache& cache, Mlp<float>::Gradients& gradients, double& squared) {
    const Eigen::RowVectorXf error = q.forward(critic_in, cache) - y;
    squared = static_cast<double>(error.squaredNorm());
    zeroed_like(gradients, q);
    q.backward(error * inv_b, cache, &gradients, nullptr);
  };
  critic(q1_, h.q1_cache, h.q1_gradients, h.squared_error_1);
  critic(q2_, h.q2_cache, h.q2_gradients, h.squared_error_2);
}

UpdateStats Sac::update(const TransitionBatch& batch) {
  const int A = dims_.action;
  const Eigen::Index B = batch.observations.cols();
  const float alpha = static_cast<float>(entropy_coef());
  UpdateScratch& s = scratch_;
  actor_input(batch.observations, batch.goals, s.actor_in);
  actor_input(batch.next_observations, batch.goals, s.actor_in_next);
  s.critic_in.resize(s.actor_in.rows() + A, B);
  s.critic_in << s.actor_in, batch.actions;
  // All noise drawn here, in one order, so that how the batch is split cannot change it.
  draw_noise(s.next_noise, A, B, rng_);
  draw_noise(s.noise, A, B, rng_);

  // Critic step: minimise 0.5 * mean (Q_i(s, a) - y)^2 for each critic.
  on_shards(B, [&](Shard& h) { critic_shard(batch, alpha, h); });
  const Shard* h = s.shards;
  const bool second = h[1].size > 0;
  both(
      [&] {
        sum_shards(q1_.gradients(), h[0].q1_gradients, h[1].q1_gradients, second);
        q1_optimizer_.step(q1_);
      },
      [&] {
        sum_shards(q2_.gradients(), h[0].q2_gradients, h[1].q2_gradients, second);
        q2_optimizer_.step(q2_);
      });
  UpdateStats stats;
  stats.critic_loss = 0.5 * (h[0].squared_error_1 + h[1].squared_error_1 + h[0].squared_error_2 + h[1].squared_error_2) /
                      static_cast<double>(B);

  // Actor step: minimise mean(alpha log pi(a|s) - min_i Q_i(s, a)), a = tanh(mean + std * noise).
  double mean_log_prob = 0;
  stats.actor_loss = actor_loss(s.actor_in, s.noise, true, &mean_log_prob);
  actor_optimizer_.step(actor_);

  // Entropy step: minimise -log(alpha) * mean(log pi + target entropy).
  if (options_.tune_entropy) entropy_optimizer_.step(log_entropy_coef_, -(mean_log_prob + *options_.target_entropy));
  stats.entropy_coef = entropy_coef();
  return stats;
}

void Sac::update_targets() {
  const auto polyak = static_cast<float>(options_.polyak);
  q1_.polyak_into(q1_target_, polyak);
  q2_.polyak_into(q2_target_, polyak);
}

// ---- Critics of a caller's own (critic_view.hpp) ----

OwnedCritic Sac::make_critic(std::mt19937_64& rng) const {
  OwnedCritic c;
  c.q = Mlp<float>(q1_.sizes(), rng, options_.init);
  c.q_target = c.q;
  c.optimizer = Adam<float>(c.q, {options_.critic_learning_rate});
  c.observation_normalizer = Normalizer(dims_.observation);
  c.goal_normalizer = Normalizer(dims_.goal);
  return c;
}

// Each critic reads [its normalised observation; its normalised goal; mu(s, g)], mu from the agent's normalisers.
Eigen::MatrixXf Sac::critic_values(const RowMatrix& observations, const RowMatrix& goals,
                                   std::span<const OwnedCritic> critics) const {
  if (observations.cols() != dims_.observation || goals.cols() != dims_.goal || observations.rows() != goals.rows())
    throw std::invalid_argument("critic_values(): observations and goals do not match the agent's dimensions");
  const Eigen::Index n = goals.rows();
  const Matrix obs = observations.transpose().cast<float>();
  const Matrix actions = mean_actions(obs, goals);
  Eigen::MatrixXf out(static_cast<Eigen::Index>(critics.size()), n);
  Matrix in(dims_.observation + dims_.goal + dims_.action, n);
  Mlp<float>::Cache cache;
  for (std::size_t k = 0; k < critics.size(); ++k) {
    const OwnedCritic& c = critics[k];
    c.observation_normalizer.normalize(obs, in.topRows(dims_.observation));
    c.goal_normalizer.normalize(goals.transpose(), in.middleRows(dims_.observation, dims_.goal));
    in.bottomRows(dims_.action) = actions;
    out.row(static_cast<Eigen::Index>(k)) = c.q.forward(in, cache);
  }
  return out;
}

// Policy evaluation of the agent's mean action: the critic step's loss with one critic, the mean
// action for the sampled one and no entropy term; the target is always clipped.
void Sac::td_step(OwnedCritic& c, const TransitionBatch& b) const {
  const Eigen::Index B = b.observations.cols();
  c.observation_normalizer.update(b.observations.transpose().cast<double>());
  c.goal_normalizer.update(b.goals);
  const double gamma = options_.gamma;
  const float low = static_cast<float>(-1.0 / (1.0 - gamma));
  Matrix in(dims_.observation + dims_.goal + dims_.action, B);
  Mlp<float>::Cache cache;
  // TD target from the critic's own target network at (s', mu(s', g)).
  c.observation_normalizer.normalize(b.next_observations, in.topRows(dims_.observation));
  c.goal_normalizer.normalize(b.goals.transpose(), in.middleRows(dims_.observation, dims_.goal));
  in.bottomRows(dims_.action) = mean_actions(b.next_observations, b.goals);
  const Eigen::RowVectorXf next = c.q_target.forward(in, cache);
  Eigen::RowVectorXf y(B);
  for (Eigen::Index i = 0; i < B; ++i)
    y[i] = std::clamp(static_cast<float>(b.rewards[i] + gamma * (1.0 - b.terminals[i]) * next[i]), low, 0.0f);
  c.observation_normalizer.normalize(b.observations, in.topRows(dims_.observation));
  in.bottomRows(dims_.action) = b.actions;
  const Eigen::RowVectorXf error = c.q.forward(in, cache) - y;
  c.q.zero_gradients();
  c.q.backward(error / static_cast<float>(B), cache, &c.q.gradients(), nullptr);
  c.optimizer.step(c.q);
}

void Sac::update_target(OwnedCritic& c) const { c.q.polyak_into(c.q_target, static_cast<float>(options_.polyak)); }

std::int64_t Sac::update_macs_per_sample() const {
  const std::int64_t critic = q1_.forward_macs(), actor = actor_.forward_macs();
  // Forward: the actor on s' and on s; six critic passes (two targets on s', the two critics on
  // (s, a) and on (s, pi(s))). Backward: parameters and inputs (two products a layer) of the two
  // critics on (s, a) and of the actor; inputs only of the two critics on (s, pi(s)).
  return (2 + 2) * actor + (6 + 2 * 2 + 2) * critic;
}

void Sac::save_policy(ByteWriter& out) const {
  out.put(dims_);
  out.put<double>(options_.log_std_min);
  out.put<double>(options_.log_std_max);
  actor_.save(out);
  observation_normalizer_.save(out);
  goal_normalizer_.save(out);
}

void Sac::load_policy(ByteReader& in) {
  const auto dims = in.get<SacDimensions>();
  if (dims.observation != dims_.observation || dims.goal != dims_.goal || dims.action != dims_.action)
    in.fail("a policy for other dimensions (observation " + std::to_string(dims.observation) + ", goal " +
            std::to_string(dims.goal) + ", action " + std::to_string(dims.action) + ")");
  options_.log_std_min = in.get<double>();
  options_.log_std_max = in.get<double>();
  Mlp<float> actor = Mlp<float>::load(in);
  if (actor.sizes() != actor_.sizes()) in.fail("an actor of other layer sizes");
  actor_ = std::move(actor);
  observation_normalizer_.load(in);
  goal_normalizer_.load(in);
}

void Sac::save(ByteWriter& out) const {
  save_policy(out);
  for (const Mlp<float>* q : {&q1_, &q2_, &q1_target_, &q2_target_}) q->save(out);
  actor_optimizer_.save(out);
  q1_optimizer_.save(out);
  q2_optimizer_.save(out);
  out.put(log_entropy_coef_);
  out.put(entropy_optimizer_);
  std::ostringstream rng;
  rng << rng_;
  out.put_string(rng.str());
}

void Sac::load(ByteReader& in) { load(in, nullptr); }

CriticSnapshot Sac::load_version_2(ByteReader& in) {
  CriticSnapshot lagged = snapshot(ValueSource::Target);  // shaped like the critics, for the size check
  load(in, &lagged);
  return lagged;
}

void Sac::load(ByteReader& in, CriticSnapshot* lagged) {
  load_policy(in);
  std::vector<Mlp<float>*> critics{&q1_, &q2_, &q1_target_, &q2_target_};
  if (lagged) critics.insert(critics.end(), {&lagged->q1, &lagged->q2});
  for (Mlp<float>* q : critics) {
    Mlp<float> loaded = Mlp<float>::load(in);
    if (loaded.sizes() != q->sizes()) in.fail("a critic of other layer sizes");
    *q = std::move(loaded);
  }
  actor_optimizer_.load(in);
  q1_optimizer_.load(in);
  q2_optimizer_.load(in);
  log_entropy_coef_ = in.get<double>();
  entropy_optimizer_ = in.get<ScalarAdam>();
  std::istringstream rng(in.get_string());
  rng >> rng_;
  if (!rng) in.fail("an unreadable random generator state");
}

}  // namespace goalbench::learner
