// goalbench report: the figure grid, the tables and index.html of sweeps (drawn by scripts/report.py).
#include "anchors.hpp"
#include "commands.hpp"
#include "sweep.hpp"

#include "goalbench/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>
#include <tuple>

namespace goalbench::cli {
namespace fs = std::filesystem;
namespace {

// Run directories (config.json and metrics.csv) under `root`, as scripts/report.py finds them:
// not below another run, not in hidden folders (a sweep's .sweep/).
void find_run_dirs(const fs::path& root, std::vector<fs::path>& runs) {
  if (fs::is_regular_file(root / "config.json") && fs::is_regular_file(root / "metrics.csv")) {
    runs.push_back(root);
    return;
  }
  std::vector<fs::path> children;
  for (const auto& entry : fs::directory_iterator(root))
    if (entry.is_directory() && entry.path().filename().string().front() != '.') children.push_back(entry.path());
  std::sort(children.begin(), children.end());
  for (const auto& child : children) find_run_dirs(child, runs);
}

// What the report sets beside the runs: the anchors of their tasks and the zero-action policy's
// success under each run's evaluation (for the runs of anchored tasks only, which is all it shows).
nlohmann::json anchor_inputs(const AnchorTable& table, const std::vector<std::string>& dirs, std::ostream& err) {
  std::set<std::string> anchored;
  nlohmann::json anchors = nlohmann::json::array();
  for (const Anchor& a : table.anchors) {
    anchored.insert(a.task);
    anchors.push_back({{"task", a.task},
                       {"steps", a.steps},
                       {"success", a.success ? nlohmann::json(*a.success) : nlohmann::json(nullptr)},
                       {"source", a.source},
                       {"note", a.note}});
  }
  nlohmann::json sources = nlohmann::json::object();
  for (const auto& [id, s] : table.sources) sources[id] = {{"cite", s.cite}, {"note", s.note}};

  std::vector<fs::path> runs;
  for (const std::string& d : dirs) find_run_dirs(d, runs);
  // Runs sharing the task, backend, episode ending and evaluation episodes share the number: one
  // measurement per distinct evaluation, played on parallel threads (each its own environment).
  struct Evaluation {
    learner::TrainOptions options;
    std::vector<fs::path> runs;
    std::unique_ptr<tasks::Env> env;  // made here, one at a time, as the trainer makes its own
    std::optional<double> rate;
    std::string error;
  };
  std::map<std::tuple<std::string, std::string, std::optional<bool>, std::uint64_t, int>, Evaluation> evaluations;
  for (const fs::path& run : runs) {
    // A run this build cannot replay (a backend or an option it does not have, assets it lacks)
    // still gets its row: only its zero-action column stays empty, and the report says why.
    try {
      const learner::TrainOptions options = learner::train_options_from_json(read_json_file(run / "config.json"));
      if (!anchored.count(options.task)) continue;
      const auto key = std::make_tuple(options.task, options.backend, options.terminate_on_success, options.eval_seed,
                                       options.eval_episodes);
      evaluations.try_emplace(key, Evaluation{options, {}, nullptr, std::nullopt, ""}).first->second.runs.push_back(run);
    } catch (const std::exception& e) {
      err << "goalbench: warning: no zero-action success for " << run.string() << ": " << e.what() << "\n";
    }
  }
  std::vector<Evaluation*> todo;
  for (auto& [key, evaluation] : evaluations) {
    try {
      evaluation.env = learner::env_factory(evaluation.options)();
    } catch (const std::exception& e) {
      evaluation.error = e.what();
    }
    todo.push_back(&evaluation);
  }
  const std::size_t threads = std::min<std::size_t>(todo.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < threads; ++w)
    pool.emplace_back([&todo, threads, w] {
      for (std::size_t i = w; i < todo.size(); i += threads) try {
          if (todo[i]->env) todo[i]->rate = zero_action_success(*todo[i]->env, todo[i]->options);
        } catch (const std::exception& e) {
          todo[i]->error = e.what();
        }
    });
  for (std::thread& t : pool) t.join();
  nlohmann::json zero = nlohmann::json::object();
  for (const Evaluation* evaluation : todo)
    for (const fs::path& run : evaluation->runs) {
      if (evaluation->rate)
        zero[fs::canonical(run).string()] = *evaluation->rate;
      else
        err << "goalbench: warning: no zero-action success for " << run.string() << ": " << evaluation->error << "\n";
    }
  return {{"sources", sources}, {"anchors", anchors}, {"zero_action", zero}};
}

}  // namespace

int run_report(const ReportOptions& o, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) throw std::runtime_error("cannot create the report folder '" + o.out_dir + "'");
  std::vector<std::string> options = {"--reach", std::to_string(o.reach)};
  if (!o.title.empty()) options.insert(options.end(), {"--title", o.title});
  if (!o.table_steps.empty()) options.insert(options.end(), {"--at", join_steps(o.table_steps)});
  std::string source;
  for (const std::string& d : o.dirs)
    if (fs::exists(fs::path(d) / "sweep.json")) {
      if (!source.empty()) source += ", ";
      source += d + "/sweep.json";
    }
  if (!source.empty()) options.insert(options.end(), {"--source", source});

  const std::string anchors_file = o.anchors.empty() ? std::string(GOALBENCH_CONFIGS_DIR) + "/anchors.yaml" : o.anchors;
  nlohmann::json inputs = anchor_inputs(read_anchors(anchors_file), o.dirs, err);
  inputs["file"] = o.anchors.empty() ? "configs/anchors.yaml" : o.anchors;  // as the user knows it
  // Handed to the script in a file beside the report folder, removed when the report is done.
  const fs::path inputs_file = fs::absolute(o.out_dir).lexically_normal().string() + ".anchors." +
                               std::to_string(::getpid()) + ".json";
  io::atomic_write(inputs_file, inputs.dump(1) + "\n");
  struct Remove {
    fs::path path;
    ~Remove() {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  } remove{inputs_file};
  options.insert(options.end(), {"--anchors", inputs_file.string()});

  out << run_report_script(o.out_dir, o.dirs, options);
  out << "wrote " << o.out_dir << "/index.html, grid.png, grid.svg, curves.csv, summary.md, summary.csv, comparisons.md, "
      << "comparisons.csv\n";
  return 0;
}

}  // namespace goalbench::cli
