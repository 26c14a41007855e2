// goalbench sweep plan: what a sweep costs (cells, env steps, core-hours) from a table of measured
// training speeds, on this machine and on a cluster.
#include "commands.hpp"
#include "sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace goalbench::cli {
namespace {

struct Costs {
  std::string machine;
  int threads = 2;
  std::map<std::string, double> rate;    // task-id prefix -> env steps/s of one run
  std::map<std::string, double> method;  // method -> cost factor
};

Costs read_costs(const std::string& path) {
  const YAML::Node root = load_yaml(path, "the cost table");
  Costs c;
  try {
    c.machine = root["machine"].as<std::string>("");
    c.threads = root["threads_per_run"].as<int>(2);
    for (const auto& kv : root["env_steps_per_second"]) c.rate[kv.first.as<std::string>()] = kv.second.as<double>();
    for (const auto& kv : root["method_cost"]) c.method[kv.first.as<std::string>()] = kv.second.as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  for (const auto& [prefix, r] : c.rate)
    if (!(r > 0)) throw std::runtime_error(path + ": env_steps_per_second of " + prefix + " must be positive");
  if (c.rate.empty()) throw std::runtime_error(path + ": no env_steps_per_second");
  return c;
}

std::string hours(double h) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(h < 10 ? 1 : 0) << h;
  return s.str();
}

}  // namespace

int run_sweep_plan(const SweepPlanOptions& o, std::ostream& out, std::ostream&) {
  const std::string costs_file = o.costs.empty() ? std::string(GOALBENCH_CONFIGS_DIR) + "/costs.yaml" : o.costs;
  const Costs costs = read_costs(costs_file);
  const Sweep sweep = read_sweep(o.file, o.scale);
  struct Row {
    int cells = 0;
    double steps = 0, core_hours = 0;
  };
  std::map<std::string, Row> by_family;
  double total_core_hours = 0, total_steps = 0, longest_hours = 0;
  for (const SweepCell& cell : sweep.cells) {
    const learner::TrainOptions opt = cell_options(cell.params);
    const std::string* family = nullptr;
    for (const auto& [prefix, rate] : costs.rate)
      if (opt.task.compare(0, prefix.size(), prefix) == 0 && (!family || prefix.size() > family->size())) family = &prefix;
    if (!family) throw std::runtime_error(costs_file + " has no speed for " + opt.task);
    const std::string method = cell.params.value("curriculum.method", std::string("random"));
    const auto factor = costs.method.find(method);
    const double seconds = static_cast<double>(opt.steps) / costs.rate.at(*family) *
                           (factor == costs.method.end() ? 1.0 : factor->second);
    Row& r = by_family[*family];
    ++r.cells;
    r.steps += static_cast<double>(opt.steps);
    r.core_hours += seconds * costs.threads / 3600.0;
    total_core_hours += seconds * costs.threads / 3600.0;
    total_steps += static_cast<double>(opt.steps);
    longest_hours = std::max(longest_hours, seconds / 3600.0);
  }
  std::vector<std::vector<std::string>> rows = {{"family", "cells", "env steps", "core-hours"}};
  for (const auto& [family, r] : by_family) {
    std::ostringstream steps;
    steps << std::setprecision(3) << r.steps;
    rows.push_back({family, std::to_string(r.cells), steps.str(), hours(r.core_hours)});
  }
  print_aligned(out, rows);
  const double here_cores = 2.0;  // this machine's kind: 2 cores (one 2-thread run at a time)
  const double cluster_cores = static_cast<double>(o.nodes) * o.cores_per_node;
  // A cluster runs whole cells, one per `threads` cores, and no faster than its longest cell.
  const double cluster_hours = std::max(
      longest_hours, total_core_hours / std::min(cluster_cores, static_cast<double>(sweep.cells.size()) * costs.threads));
  std::ostringstream env_steps;
  env_steps << std::setprecision(3) << total_steps;
  out << sweep.name << ": " << sweep.cells.size() << " cells, " << env_steps.str() << " env steps, "
      << hours(total_core_hours) << " core-hours; on this machine (" << here_cores << " cores): "
      << hours(total_core_hours / here_cores) << " hours; on " << o.nodes << " nodes of " << o.cores_per_node
      << " cores: " << hours(cluster_hours) << " hours (the longest cell: " << hours(longest_hours) << ")\n"
      << "(speeds from " << costs_file << ": " << costs.machine << ")\n";
  return 0;
}

}  // namespace goalbench::cli
