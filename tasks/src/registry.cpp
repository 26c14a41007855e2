#include "goalbench/tasks/registry.hpp"

#include "../fetch/fetch.hpp"
#include "../fetch/fetch_expert.hpp"
#include "../hand/hand.hpp"
#include "../hand/hand_expert.hpp"
#include "../maze/maze.hpp"
#include "../panda/panda.hpp"

#include <functional>
#include <stdexcept>
#include <utility>

namespace goalbench::tasks {
namespace {

using Factory = std::function<std::unique_ptr<Env>(const EnvOptions&)>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> tasks = [] {
    std::vector<std::pair<std::string, Factory>> t;
    for (auto config : {fetch::reach_config(), fetch::push_config(), fetch::slide_config(),
                        fetch::pick_and_place_config()})
      t.emplace_back(config.id, [config](const EnvOptions& o) { return std::make_unique<fetch::FetchEnv>(config, o); });
    t.emplace_back("HandReach-v0", [](const EnvOptions& o) { return std::make_unique<hand::HandReachEnv>(o); });
    for (const auto& config : hand::manipulate_configs())
      t.emplace_back(config.id, [config](const EnvOptions& o) { return std::make_unique<hand::HandManipulateEnv>(config, o); });
    for (const auto& config : panda::all_configs())
      t.emplace_back(config.id, [config](const EnvOptions& o) { return std::make_unique<panda::PandaEnv>(config, o); });
    for (const maze::MazeLayout* layout : {&maze::maze_a(), &maze::maze_b(), &maze::maze_c()})
      t.emplace_back(layout->id, [layout](const EnvOptions& o) { return std::make_unique<maze::MazeEnv>(*layout, o); });
    return t;
  }();
  return tasks;
}

[[noreturn]] void unknown(const std::string& id) {
  std::string known;
  for (const auto& [name, factory] : registry()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown task id '" + id + "' (known: " + known + ")");
}

}  // namespace

std::vector<std::string> task_ids() {
  std::vector<std::string> ids;
  for (const auto& [name, factory] : registry()) ids.push_back(name);
  return ids;
}

std::unique_ptr<Env> make_env(const std::string& id, const EnvOptions& options) {
  for (const auto& [name, factory] : registry())
    if (name == id) return factory(options);
  unknown(id);
}

std::unique_ptr<Policy> make_scripted_policy(const std::string& id) {
  if (auto expert = fetch::make_fetch_expert(id)) return expert;
  if (auto expert = maze::make_maze_expert(id)) return expert;
  if (auto expert = hand::make_hand_expert(id)) return expert;
  if (auto expert = panda::make_panda_expert(id)) return expert;
  unknown(id);
}

}  // namespace goalbench::tasks
