// The command line parser (CLI11) and the dispatch to the commands.
#include "goalbench/cli/cli.hpp"

#include "commands.hpp"

#include "goalbench/physics/world.hpp"

#include <CLI/CLI.hpp>

#include <climits>
#include <exception>
#include <string>

namespace goalbench::cli {
namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// "goalbench rollout" for the deepest subcommand the parser got to.
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  const CLI::App* at = &app;
  while (true) {
    const auto subs = at->get_subcommands();
    if (subs.empty()) break;
    at = subs.front();
    path += " " + at->get_name();
  }
  return path;
}

}  // namespace

int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  try {
    CLI::App app{"goalbench: goal-conditioned RL tasks on Bullet (Fetch), with a MuJoCo reference.", "goalbench"};
    app.require_subcommand(1);
    app.footer("Run 'goalbench <command> --help' for the options of a command.");

    const std::vector<std::string> backends = physics::backend_names();
    const std::string backends_text = [&] {
      std::string s;
      for (const auto& b : backends) s += (s.empty() ? "" : ", ") + b;
      return s;
    }();

    // ---- list ----
    ListOptions list_options;
    CLI::App* list = app.add_subcommand("list", "List the registered task ids, one per line.");
    list->add_flag("--details", list_options.details,
                   "Also print, after a tab, the observation/goal/action dimensions, the episode length, "
                   "the success threshold and the task's description");

    // ---- rollout ----
    RolloutOptions rollout_options;
    CLI::App* rollout = app.add_subcommand(
        "rollout", "Run episodes of a task with a policy, or replay an open-loop action file.");
    rollout->add_option("--task", rollout_options.task, "Task id (see 'goalbench list')")->required();
    CLI::Option* policy_opt =
        rollout->add_option("--policy", rollout_options.policy, "Policy: random, zero or scripted (the task's expert)")
            ->check(CLI::IsMember({"random", "zero", "scripted"}));
    CLI::Option* episodes_opt =
        rollout->add_option("--episodes", rollout_options.episodes,
                            "Number of episodes (default 1; with --actions: the episodes in the file)")
            ->check(CLI::Range(1, INT_MAX));
    rollout->add_option("--seed", rollout_options.seed,
                        "Seed: episode e uses env reset(seed + e) and policy reset(seed + e) (default 0)");
    rollout->add_option("--backend", rollout_options.backend, "Physics backend (" + backends_text + "; default " +
                                                                  backends.front() + ")")
        ->check(CLI::IsMember(backends));
    rollout->add_flag("--json", rollout_options.json,
                      "Print one JSON object {task, backend, policy, seed, episodes: [{return, length, success}], "
                      "success_rate} instead of text");
    rollout->add_option("--trace", rollout_options.trace,
                        "Write a CSV trace, one row per step: episode,t,a0..,o0..,ag0..,dg0..,reward,success "
                        "(observation and goals after the step, 17 significant digits; written atomically)");
    CLI::Option* actions_opt =
        rollout->add_option("--actions", rollout_options.actions,
                            "Replay an open-loop action CSV instead of a policy: columns episode,t,a0.. read by "
                            "name (a trace works; other columns are ignored); an episode ends when its actions "
                            "run out or at its step limit");
    policy_opt->excludes(actions_opt);
    rollout->add_flag("--terminate-on-success", rollout_options.terminate_on_success,
                      "End an episode at the first successful step (default: the task's setting)");
    rollout->footer(
        "Success of an episode = is_success of its last step. One of --policy or --actions is required.");

    // ---- bench physics ----
    CLI::App* bench = app.add_subcommand("bench", "Benchmarks.");
    bench->require_subcommand(1);
    BenchPhysicsOptions bench_options;
    CLI::App* physics_cmd = bench->add_subcommand(
        "physics", "Env steps per second of each task, beside the MuJoCo reference of the same task.");
    physics_cmd->add_option("--task", bench_options.task, "Task id, or 'all' for every registered task (default all)");
    physics_cmd->add_option("--steps", bench_options.steps, "Env steps per task and per implementation (default 2000)")
        ->check(CLI::Range(2, INT_MAX));
    physics_cmd->add_option("--backend", bench_options.backend, "Physics backend (" + backends_text + "; default " +
                                                                     backends.front() + ")")
        ->check(CLI::IsMember(backends));
    CLI::Option* reference_opt =
        physics_cmd
            ->add_option("--reference", bench_options.reference_dir,
                         std::string("Reference-assets folder with the Gymnasium-Robotics MJCF (default ") +
                             GOALBENCH_REFERENCE_DIR_DEFAULT + ")")
            ->check(CLI::ExistingDirectory);
    physics_cmd->add_flag("--json", bench_options.json,
                          "Print JSON {benchmark, steps, tasks: [{task, backend, env_steps_per_s, "
                          "reference_env_steps_per_s, ratio}]} (null where there is no reference)");
    physics_cmd->add_option("--seed", bench_options.seed, "Seed of the resets and the random actions (default 0)");
    physics_cmd->footer(
        "Ours: reset(seed), uniform random actions (random policy reset with seed), a new episode every "
        "max_episode_steps; only the step() calls are timed (steady_clock). Reference (tasks with an MJCF in "
        "the reference folder): reference_env_steps_per_second, the Python env's logic on MuJoCo, which also "
        "times its resets and observation reads. To be fair on a noisy machine the measurements are "
        "interleaved, ours, reference, ours, reference, in two rounds of N/2 steps each, and the best round of "
        "each is reported. ratio = ours / reference; us/step = 1e6 / steps per second.");

    // ---- compare ----
    CompareOptions compare_options;
    CLI::App* compare = app.add_subcommand(
        "compare", "The same task on several physics backends: speed, success, contacts and open-loop divergence.");
    compare->add_option("--task", compare_options.task, "Task id, or 'all' for every registered task")->required();
    compare->add_option("--backends", compare_options.backends,
                        "Comma-separated backends, at least two, the first is the reference; a backend may repeat "
                        "(known: " + backends_text + "; default: all of them)");
    compare->add_option("--episodes", compare_options.episodes, "Episodes per task and backend (default 5)")
        ->check(CLI::Range(1, INT_MAX));
    compare->add_option("--seed", compare_options.seed,
                        "Seed: episode e uses env reset(seed + e) and policy reset(seed + e) (default 0)");
    compare->add_option("--policy", compare_options.policy,
                        "Policy: scripted (the task's expert; default), random or zero")
        ->check(CLI::IsMember({"random", "zero", "scripted"}));
    compare->add_flag("--json", compare_options.json,
                      "Print one JSON object {tasks: [{task, backends: [{backend, env_steps_per_s, success_rate, "
                      "contacts_per_step, divergence: {mean, max, per_step_mean, per_step_max}, "
                      "initial_difference}]}]} instead of tables");
    compare->add_option("--out", compare_options.out_dir,
                        "Also write DIR/compare.md, DIR/compare.json, DIR/divergence_<task>.csv and the plot "
                        "DIR/divergence.png (scripts/plot_divergence.py with /usr/bin/python3 and matplotlib, or "
                        "$GOALBENCH_PYTHON); files are written atomically");
    compare->footer(
        "Per task and backend: env steps/s (only step() is timed), the success rate of the policy run closed "
        "loop on that backend (is_success of the last step), contacts per step (after each step). Divergence: "
        "the first backend's closed-loop actions are replayed open loop on every backend (the first included, "
        "a determinism check) from the same reset seeds, and the achieved goals (the gripper for Reach, the "
        "object otherwise) are compared: the Euclidean distance to the first backend's at each step t, mean "
        "and max over the episodes per t, and over all steps; initial difference: at reset (t = 0), max over "
        "the episodes.");

    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e, out, err);  // --help
      err << "goalbench: error: " << one_line(e.what()) << " (run '" << command_path(app) << " --help')\n";
      return 2;
    }

    rollout_options.episodes_given = episodes_opt->count() > 0;
    bench_options.reference_given = reference_opt->count() > 0;
    if (*list) return run_list(list_options, out);
    if (*rollout) return run_rollout(rollout_options, out, err);
    if (*physics_cmd) return run_bench_physics(bench_options, out, err);
    if (*compare) return run_compare(compare_options, out, err);
    err << "goalbench: error: no command (run 'goalbench --help')\n";
    return 2;
  } catch (const UsageError& e) {
    err << "goalbench: error: " << one_line(e.what()) << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "goalbench: error: " << one_line(e.what()) << '\n';
    return 1;
  } catch (...) {
    err << "goalbench: error: unknown exception\n";
    return 1;
  }
}

}  // namespace goalbench::cli
