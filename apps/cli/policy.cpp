// The policies a command can run: built in (random, zero, scripted) or trained (a run directory).
#include "commands.hpp"

#include "goalbench/learner/trainer.hpp"
#include "goalbench/tasks/registry.hpp"

#include <filesystem>

namespace goalbench::cli {

std::unique_ptr<tasks::Policy> make_policy(const std::string& name, const tasks::TaskSpec& spec) {
  if (name == "random") return tasks::make_random_policy(spec.action_dim);
  if (name == "zero") return tasks::make_zero_policy(spec.action_dim);
  if (name == "scripted") return tasks::make_scripted_policy(spec.id);
  if (std::filesystem::is_directory(name)) return learner::load_policy(name, spec);
  throw UsageError("unknown policy '" + name + "' (known: random, zero, scripted, or a run directory of 'goalbench train')");
}

}  // namespace goalbench::cli
