// goalbench list [--details]
#include "commands.hpp"

#include "goalbench/tasks/registry.hpp"

namespace goalbench::cli {

int run_list(const ListOptions& options, std::ostream& out) {
  for (const std::string& id : tasks::task_ids()) {
    if (!options.details) {
      out << id << '\n';
      continue;
    }
    // The spec lives in the env; constructing one is cheap enough (tens of ms) for a listing.
    const auto env = tasks::make_env(id);
    const tasks::TaskSpec& s = env->spec();
    out << id << '\t' << "obs/goal/action " << s.observation_dim << '/' << s.goal_dim << '/' << s.action_dim
        << ", episode " << s.max_episode_steps << " steps, threshold " << s.distance_threshold;
    if (!s.details.empty()) out << ", " << s.details;
    out << '\n';
  }
  return 0;
}

}  // namespace goalbench::cli
