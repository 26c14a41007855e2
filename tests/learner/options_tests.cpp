// The option table of a training run: config.json from it, its validation, and setting by name.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "goalbench/learner/trainer.hpp"

namespace goalbench::learner {
namespace {

std::string complaint(const TrainOptions& o) {
  try {
    validate(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrainOptionTable, EnumsConvertByTheirNames) {
  EXPECT_EQ(name_of(ReplayPriority::Energy), "energy");
  EXPECT_EQ(enum_from_name<ReplayPriority>("uniform"), ReplayPriority::Uniform);
  EXPECT_FALSE(enum_from_name<ReplayPriority>("energetic"));
  EXPECT_EQ(enum_name_list<Init>(), (std::vector<std::string>{"xavier", "he"}));
  EXPECT_EQ(join_choices({"a", "b", "c"}), "a, b or c");
}

// config.json keeps the layout of the run directories written before the table: every key, with
// the enums as their names and an unset option as null.
TEST(TrainOptionTable, WritesTheConfigurationAsBefore) {
  TrainOptions o;
  o.replay_priority = ReplayPriority::Energy;
  const nlohmann::json j = to_json(o);
  std::set<std::string> keys, sac_keys;
  for (const auto& [key, value] : j.items()) keys.insert(key);
  for (const auto& [key, value] : j.at("sac").items()) sac_keys.insert(key);
  EXPECT_EQ(keys, (std::set<std::string>{"algorithm",
                                         "task",
                                         "backend",
                                         "her",
                                         "her_k",
                                         "steps",
                                         "seed",
                                         "envs",
                                         "updates_per_step",
                                         "target_update_every",
                                         "batch_size",
                                         "buffer_capacity",
                                         "eval_every",
                                         "eval_episodes",
                                         "eval_seed",
                                         "terminate_on_success",
                                         "checkpoint_buffer",
                                         "random_action_prob",
                                         "drop_goal_switches",
                                         "replay_priority",
                                         "energy_clip",
                                         "curriculum",
                                         "sac"}));
  EXPECT_EQ(sac_keys, (std::set<std::string>{"hidden", "actor_learning_rate", "critic_learning_rate",
                                             "entropy_learning_rate", "gamma", "polyak", "action_l2",
                                             "initial_entropy_coef", "tune_entropy", "target_entropy", "clip_target",
                                             "log_std_min", "log_std_max", "init", "parallel_update"}));
  EXPECT_EQ(j["algorithm"], "sac+her");
  EXPECT_EQ(j["replay_priority"], "energy");
  EXPECT_EQ(j["sac"]["init"], "xavier");
  EXPECT_TRUE(j["terminate_on_success"].is_null());
  EXPECT_TRUE(j["sac"]["target_entropy"].is_null());
  EXPECT_EQ(j["her_k"].dump(), "4.0");
  EXPECT_EQ(j["seed"].dump(), "0");
  // And reads back to the same options.
  EXPECT_EQ(to_json(train_options_from_json(j)), j);
}

TEST(TrainOptionTable, ReadingNamesTheField) {
  const nlohmann::json good = to_json(TrainOptions{});
  auto error = [](const nlohmann::json& j) {
    try {
      train_options_from_json(j);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  nlohmann::json j = good;
  j.erase("envs");
  EXPECT_EQ(error(j), "config.json: missing field 'envs'");
  j = good;
  j["sac"]["hidden"] = "wide";
  EXPECT_EQ(error(j), "config.json sac: field 'hidden' has the wrong type");
  j = good;
  j["sac"]["init"] = "orthogonal";
  EXPECT_EQ(error(j), "config.json sac: field 'init' is 'orthogonal', expected xavier or he");
  j = good;
  j["replay_priority"] = "energetic";
  EXPECT_NE(error(j).find("'energetic', expected uniform or energy"), std::string::npos) << error(j);
  j = good;
  j.erase("sac");
  EXPECT_EQ(error(j), "config.json: missing field 'sac'");
  // Options added later read as their defaults when missing.
  j = good;
  j.erase("energy_clip");
  j.erase("curriculum");
  j["sac"].erase("action_l2");
  const TrainOptions read = train_options_from_json(j);
  EXPECT_EQ(read.energy_clip, 0.5);
  EXPECT_TRUE(read.curriculum.is_null());
  EXPECT_EQ(read.sac.action_l2, 0.0);
}

TEST(TrainOptionTable, ValidationNamesTheFlag) {
  EXPECT_EQ(complaint(TrainOptions{}), "");
  TrainOptions o;
  o.envs = 0;
  EXPECT_EQ(complaint(o), "--envs must be in [1, 256]");
  o = {};
  o.her_k = 0;
  EXPECT_EQ(complaint(o), "--her-k must be positive");
  o = {};
  o.random_action_prob = 1.5;
  EXPECT_EQ(complaint(o), "--random-actions must be a probability in [0, 1]");
  o = {};
  o.updates_per_step = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(complaint(o), "--updates-per-step must be >= 0");
  o = {};
  o.energy_clip = std::numeric_limits<double>::infinity();
  EXPECT_EQ(complaint(o), "--energy-clip must be positive");
  o = {};
  o.sac.hidden = {};
  EXPECT_EQ(complaint(o), "--hidden takes 1 to 16 values");
  o = {};
  o.sac.hidden = {64, 0};
  EXPECT_EQ(complaint(o), "--hidden must be in [1, 65536]");
  o = {};
  o.backend = "havok";
  EXPECT_NE(complaint(o).find("--backend is 'havok', expected bullet"), std::string::npos) << complaint(o);
  o = {};
  o.sac.initial_entropy_coef = 0;  // an option without a flag goes by its name
  EXPECT_EQ(complaint(o), "sac.initial_entropy_coef must be positive");
}

TEST(TrainOptionTable, FlagsDeriveFromTheNames) {
  const auto& table = train_option_table();
  EXPECT_EQ(table.find("her_k")->display_name(), "--her-k");
  EXPECT_EQ(table.find("sac.gamma")->display_name(), "--gamma");
  EXPECT_EQ(table.find("sac.critic_learning_rate")->display_name(), "--lr");
  EXPECT_EQ(table.find("buffer_capacity")->display_name(), "--buffer");
  EXPECT_EQ(table.find("checkpoint_buffer")->display_name(), "--no-buffer-checkpoint");
  EXPECT_TRUE(table.find("sac.init")->flags.empty());
  std::set<std::string> names;
  for (const auto& option : table.options()) {
    EXPECT_TRUE(names.insert(option.name).second) << option.name << " is declared twice";
    EXPECT_FALSE(option.help.empty()) << option.name;
  }
}

// What a sweep does: set options by name from JSON values, each checked as config.json's fields are.
TEST(TrainOptionTable, SetsAnOptionByName) {
  const auto& table = train_option_table();
  TrainOptions o;
  table.set(o, "sac.gamma", 0.9);
  table.set(o, "replay_priority", "energy");
  table.set(o, "sac.hidden", {32, 32});
  table.set(o, "terminate_on_success", true);
  EXPECT_EQ(o.gamma, 0.9);
  EXPECT_EQ(o.replay_priority, ReplayPriority::Energy);
  EXPECT_EQ(o.sac.hidden, (std::vector<int>{32, 32}));
  EXPECT_EQ(o.terminate_on_success, true);
  table.set(o, "sac.gamma", nullptr);
  EXPECT_FALSE(o.gamma);
  auto refused = [&](const std::string& name, const nlohmann::json& value) {
    const nlohmann::json before = to_json(o);
    try {
      table.set(o, name, value);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(to_json(o), before) << "a refused value changed the options";
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused("envs", 0), "--envs must be in [1, 256]");
  EXPECT_EQ(refused("envs", "two"), "--envs has the wrong type");
  EXPECT_EQ(refused("replay_priority", "energetic"), "--replay-priority is 'energetic', expected uniform or energy");
  EXPECT_EQ(refused("sac.nonsense", 1), "no option 'sac.nonsense'");
}

}  // namespace
}  // namespace goalbench::learner
