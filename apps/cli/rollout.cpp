// goalbench rollout: run episodes of a task with a policy (or an open-loop action file).
#include "commands.hpp"

#include "goalbench/io/atomic_file.hpp"
#include "goalbench/physics/world.hpp"
#include "goalbench/tasks/episode.hpp"
#include "goalbench/tasks/registry.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

namespace goalbench::cli {
namespace {

// Writes a temporary beside FILE and renames it to FILE on commit() (io::AtomicFile), so that a
// failure leaves no partial file under the final name (the temporary is removed if commit() is
// never reached).
class TraceWriter {
 public:
  TraceWriter(const std::string& path, const tasks::TaskSpec& spec) : file_(path), spec_(spec) {
    out_.open(file_.temporary(), std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot write trace file '" + path + "'");
    out_ << std::setprecision(17);
    out_ << "episode,t";
    auto columns = [&](const char* prefix, int n) {
      for (int i = 0; i < n; ++i) out_ << ',' << prefix << i;
    };
    columns("a", spec.action_dim);
    columns("o", spec.observation_dim);
    columns("ag", spec.goal_dim);
    columns("dg", spec.goal_dim);
    out_ << ",reward,success\n";
  }
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  void row(int episode, int t, const tasks::Vector& action, const tasks::StepResult& r) {
    out_ << episode << ',' << t;
    auto values = [&](const tasks::Vector& v, int n, const char* what) {
      if (v.size() != n)
        throw std::logic_error(spec_.id + ": " + what + " has " + std::to_string(v.size()) + " entries, the spec says " +
                               std::to_string(n));
      for (Eigen::Index i = 0; i < v.size(); ++i) out_ << ',' << v[i];
    };
    values(action, spec_.action_dim, "the action");
    values(r.observation.observation, spec_.observation_dim, "the observation");
    values(r.observation.achieved_goal, spec_.goal_dim, "the achieved goal");
    values(r.observation.desired_goal, spec_.goal_dim, "the desired goal");
    out_ << ',' << r.reward << ',' << (r.is_success ? 1 : 0) << '\n';
  }

  void commit() {
    out_.close();
    if (!out_) throw std::runtime_error("error writing trace file '" + file_.path().string() + "'");
    file_.commit();
  }

 private:
  io::AtomicFile file_;  // declared before out_: the stream is closed before the temporary is removed
  const tasks::TaskSpec& spec_;
  std::ofstream out_;
};

// Each step's row of the trace.
class TraceRows final : public tasks::EpisodeObserver {
 public:
  TraceRows(TraceWriter& trace, int episode) : trace_(trace), episode_(episode) {}
  void after_step(const tasks::Env&, int t, const tasks::Vector& action, const tasks::StepResult& r) override {
    trace_.row(episode_, t, action, r);
  }

 private:
  TraceWriter& trace_;
  int episode_;
};

}  // namespace

int run_rollout(const RolloutOptions& o, std::ostream& out, std::ostream& err) {
  const bool replay = !o.actions.empty();
  if (replay == !o.policy.empty())
    throw UsageError(replay ? "--policy and --actions exclude each other" : "one of --policy or --actions is required");

  tasks::EnvOptions env_options;
  env_options.backend = o.backend.empty() ? physics::backend_names().front() : o.backend;
  if (o.terminate_on_success) env_options.terminate_on_success = true;
  const auto env = tasks::make_env(o.task, env_options);
  const tasks::TaskSpec& spec = env->spec();

  std::unique_ptr<tasks::Policy> policy;
  ActionTable table;
  int episodes = o.episodes.value_or(1);
  if (replay) {
    table = read_actions_csv(o.actions, spec.action_dim);
    if (table.episodes.empty()) throw std::runtime_error("actions file '" + o.actions + "' has no actions");
    if (!o.episodes) episodes = static_cast<int>(table.episodes.rbegin()->first) + 1;
    for (int e = 0; e < episodes; ++e)
      if (!table.episodes.count(e))
        throw std::runtime_error("actions file '" + o.actions + "' has no actions for episode " + std::to_string(e) +
                                 " (it has episodes " + std::to_string(table.episodes.begin()->first) + ".." +
                                 std::to_string(table.episodes.rbegin()->first) + ")");
  } else {
    policy = make_policy(o.policy, spec);
  }

  std::unique_ptr<TraceWriter> trace;
  if (!o.trace.empty()) trace = std::make_unique<TraceWriter>(o.trace, spec);

  std::vector<tasks::EpisodeResult> results;
  for (int e = 0; e < episodes; ++e) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(e);
    std::optional<TraceRows> rows;
    if (trace) rows.emplace(*trace, e);
    tasks::EpisodeObserver* observer = rows ? &*rows : nullptr;
    const std::vector<tasks::Vector>* actions = replay ? &table.episodes.at(e) : nullptr;
    const tasks::EpisodeResult result =
        actions ? tasks::replay_actions(*env, *actions, seed, observer) : tasks::run_episode(*env, *policy, seed, observer);
    if (actions && result.length < static_cast<int>(actions->size()))
      err << "goalbench: warning: episode " << e << " ended after " << result.length << " of its "
          << actions->size() << " actions in '" << o.actions << "'\n";
    results.push_back(result);
  }
  if (trace) trace->commit();

  int successes = 0;
  for (const tasks::EpisodeResult& r : results) successes += r.success ? 1 : 0;
  const double rate = episodes > 0 ? static_cast<double>(successes) / episodes : 0.0;

  if (o.json) {
    nlohmann::ordered_json j;
    j["task"] = spec.id;
    j["backend"] = env_options.backend;
    j["policy"] = replay ? "actions" : o.policy;
    if (replay) j["actions_file"] = o.actions;
    j["seed"] = o.seed;
    j["episodes"] = nlohmann::ordered_json::array();
    for (const tasks::EpisodeResult& r : results)
      j["episodes"].push_back({{"return", r.ret}, {"length", r.length}, {"success", r.success}});
    j["success_rate"] = rate;
    out << j.dump(2) << '\n';
  } else {
    for (int e = 0; e < episodes; ++e)
      out << "episode " << e << ": return " << results[e].ret << ", length " << results[e].length << ", success "
          << (results[e].success ? "yes" : "no") << '\n';
    std::ostringstream r;
    r << std::fixed << std::setprecision(2) << rate;
    out << "success rate " << r.str() << " (" << successes << '/' << episodes << ")\n";
  }
  return 0;
}

}  // namespace goalbench::cli
