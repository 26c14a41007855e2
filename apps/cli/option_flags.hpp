// Internal to goalbench_cli: the command-line flags of an option table (learner/options.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "goalbench/learner/options.hpp"

namespace goalbench::cli {

// Adds a flag to `command` for each option of `table` that has one. A flag's value goes into
// `target` through the table, which checks it as it checks the JSON field: a bad value is a parse
// error naming the flag. `target` and `table` must outlive the parse.
template <typename S>
void add_option_flags(CLI::App& command, const learner::OptionTable<S>& table, S& target) {
  using learner::OptionKind;
  for (const learner::Option<S>& option : table.options()) {
    if (option.flags.empty()) continue;
    auto set = [&table, &target, name = option.name](const nlohmann::json& value) {
      try {
        table.set(target, name, value);
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError(e.what());
      }
    };
    auto add = [&]<typename T>(T*) {
      return command.add_option_function<T>(
          option.flags, [set](const T& v) { set(nlohmann::json(v)); }, option.help);
    };
    CLI::Option* flag = nullptr;
    switch (option.kind) {
      case OptionKind::Bool:
      case OptionKind::OptionalBool:
        command.add_flag_function(
            option.flags, [set](std::int64_t count) { set(nlohmann::json(count > 0)); }, option.help);
        break;
      case OptionKind::Int:
        flag = add(static_cast<int*>(nullptr));
        break;
      case OptionKind::Int64:
        flag = add(static_cast<std::int64_t*>(nullptr));
        break;
      case OptionKind::UInt64:
        flag = add(static_cast<std::uint64_t*>(nullptr));
        break;
      case OptionKind::Double:
      case OptionKind::OptionalDouble:
        flag = add(static_cast<double*>(nullptr));
        break;
      case OptionKind::String:
      case OptionKind::Enum:
        flag = add(static_cast<std::string*>(nullptr));
        break;
      case OptionKind::IntList:
        flag = add(static_cast<std::vector<int>*>(nullptr));
        if (option.max_items > 0) flag->expected(option.min_items, option.max_items);
        break;
      case OptionKind::Json:
        throw std::logic_error("option '" + option.name + "' cannot be a flag");
    }
    if (flag && !option.requirement().empty()) flag->type_name(flag->get_type_name() + " " + option.requirement());
    if (flag && !option.choices.empty()) {
      std::string names;
      for (const auto& c : option.choices) names += (names.empty() ? "" : ",") + c;
      flag->type_name("{" + names + "}");
    }
  }
}

}  // namespace goalbench::cli
