// Internal to goalbench_cli: the commands behind the parser, and the errors they report.
#pragma once

#include "goalbench/tasks/env.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace goalbench::cli {

// Prints rows as columns: the first left-aligned, the others right-aligned, two spaces apart.
void print_aligned(std::ostream& out, const std::vector<std::vector<std::string>>& rows);

// A command line that parsed but makes no sense (exit code 2, like CLI11's own parse errors).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ListOptions {
  bool details = false;
};
int run_list(const ListOptions& options, std::ostream& out);

struct RolloutOptions {
  std::string task;
  std::string policy;  // random | zero | scripted; empty with --actions
  int episodes = 1;
  bool episodes_given = false;
  std::uint64_t seed = 0;
  std::string backend;
  bool json = false;
  std::string trace;    // CSV file to write, empty: none
  std::string actions;  // CSV file to replay, empty: none
  bool terminate_on_success = false;
};
int run_rollout(const RolloutOptions& options, std::ostream& out, std::ostream& err);

struct BenchPhysicsOptions {
  std::string task = "all";
  int steps = 2000;
  std::string backend;
  std::string reference_dir;  // empty: GOALBENCH_REFERENCE_DIR_DEFAULT
  bool reference_given = false;
  bool json = false;
  std::uint64_t seed = 0;
};
int run_bench_physics(const BenchPhysicsOptions& options, std::ostream& out, std::ostream& err);

struct CompareOptions {
  std::string task;      // a task id or "all"
  std::string backends;  // comma-separated; empty: every backend of this build
  int episodes = 5;
  std::uint64_t seed = 0;
  std::string policy = "scripted";  // scripted | random | zero
  bool json = false;
  std::string out_dir;  // empty: none
};
int run_compare(const CompareOptions& options, std::ostream& out, std::ostream& err);

// An open-loop action file: episode -> its actions in t order.
struct ActionTable {
  std::map<long long, std::vector<tasks::Vector>> episodes;
};
// Reads a CSV with a header naming at least `episode`, `t` and a0..a{action_dim-1} (other columns,
// e.g. those of a trace, are ignored). Throws std::runtime_error naming the file and the line for
// a missing column, a wrong action count, a malformed or non-finite number, a repeated (episode, t).
ActionTable read_actions_csv(const std::string& path, int action_dim);

}  // namespace goalbench::cli
