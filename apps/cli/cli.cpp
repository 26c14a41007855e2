// The command line parser (CLI11) and the dispatch to the commands: one registration per command,
// which declares its options and returns what runs it.
#include "goalbench/cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <climits>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "goalbench/physics/world.hpp"
#include "goalbench/reference/reference_env.hpp"
#include "goalbench/tasks/registry.hpp"
#include "option_flags.hpp"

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

// A registered command: its subcommand, and what runs it once the command line parsed (the
// options it parsed into live in the closure).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

struct Backends {
  explicit Backends(std::vector<std::string> backend_names) : names(std::move(backend_names)) {
    for (const auto& b : names) text += (text.empty() ? "" : ", ") + b;
  }
  std::vector<std::string> names;
  std::string text;
  std::string help() const { return "Physics backend (" + text + "; default " + names.front() + ")"; }
};

// --reference DIR for the reference backend. It sets GOALBENCH_REFERENCE_DIR in this process, which
// reference::reference_dir() reads and the processes it starts (a sweep's cells) inherit.
void add_reference_option(CLI::App& c) {
  c.add_option_function<std::string>(
       "--reference",
       [](const std::string& dir) {
         ::setenv("GOALBENCH_REFERENCE_DIR", std::filesystem::absolute(dir).c_str(), 1);
       },
       std::string("Reference-assets folder of --backend reference (default: $GOALBENCH_REFERENCE_DIR, else ") +
           GOALBENCH_REFERENCE_DIR_DEFAULT + ")")
      ->check(CLI::ExistingDirectory);
}

Command register_list(CLI::App& app, std::ostream& out) {
  auto o = std::make_shared<ListOptions>();
  CLI::App* c = app.add_subcommand("list", "List the registered task ids, one per line.");
  c->add_flag("--details", o->details,
              "Also print, after a tab, the observation/goal/action dimensions, the episode length, "
              "the success threshold and the task's description");
  return {c, [o, &out] { return run_list(*o, out); }};
}

Command register_rollout(CLI::App& app, const Backends& backends, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<RolloutOptions>();
  CLI::App* c =
      app.add_subcommand("rollout", "Run episodes of a task with a policy, or replay an open-loop action file.");
  c->add_option("--task", o->task, "Task id (see 'goalbench list')")->required();
  CLI::Option* policy_opt =
      c->add_option("--policy", o->policy,
                    "Policy: random, zero, scripted (the task's expert) or a run directory of 'goalbench train'");
  c->add_option("--episodes", o->episodes, "Number of episodes (default 1; with --actions: the episodes in the file)")
      ->check(CLI::Range(1, INT_MAX));
  CLI::Option* seed_opt = c->add_option(
      "--seed", o->seed,
      "Seed: episode e uses env reset(seed + e) and policy reset(seed + e) (default 0; a replay of a file with a "
      "seed column resets each episode with its recorded seed, and a --seed that contradicts it is an error)");
  c->add_option("--backend", o->backend, backends.help())->check(CLI::IsMember(backends.names));
  add_reference_option(*c);
  c->add_flag("--json", o->json,
              "Print one JSON object {task, backend, policy, seed, episodes: [{return, length, success}], "
              "success_rate} instead of text");
  c->add_option("--trace", o->trace,
                "Write a CSV trace, one row per step: episode,t,a0..,o0..,ag0..,dg0..,reward,success,seed "
                "(observation and goals after the step, 17 significant digits; seed: the episode's reset seed; "
                "written atomically)");
  CLI::Option* actions_opt =
      c->add_option("--actions", o->actions,
                    "Replay an open-loop action CSV instead of a policy: columns episode,t,a0.. read by "
                    "name (a trace works; other columns are ignored), each episode's rows in t order from 0 "
                    "without gaps; an episode ends when its actions run out or at its step limit");
  policy_opt->excludes(actions_opt);
  c->add_flag("--check", o->check,
              "With --actions FILE (a trace): compare each replayed step's observation and goals with FILE's "
              "o..,ag..,dg.. columns, bit for bit; the first difference is an error naming the episode, t, line "
              "and column")
      ->needs(actions_opt);
  c->add_flag("--terminate-on-success", o->terminate_on_success,
              "End an episode at the first successful step (default: the task's setting)");
  c->footer("Success of an episode = is_success of its last step. One of --policy or --actions is required.");
  return {c, [o, seed_opt, &out, &err] {
            o->seed_given = seed_opt->count() > 0;
            return run_rollout(*o, out, err);
          }};
}

Command register_bench_physics(CLI::App& bench, const Backends& backends, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<BenchPhysicsOptions>();
  CLI::App* c = bench.add_subcommand(
      "physics", "Env steps per second of each task, beside the MuJoCo reference of the same task.");
  c->add_option("--task", o->task, "Task id, or 'all' for every registered task (default all)");
  c->add_option("--steps", o->steps, "Env steps per task and per implementation (default 2000)")
      ->check(CLI::Range(2, INT_MAX));
  c->add_option("--backend", o->backend, backends.help())->check(CLI::IsMember(backends.names));
  c->add_option("--reference", o->reference_dir,
                std::string("Reference-assets folder with the Gymnasium-Robotics MJCF (default $GOALBENCH_REFERENCE_DIR, "
                            "else ") +
                    GOALBENCH_REFERENCE_DIR_DEFAULT + ")")
      ->check(CLI::ExistingDirectory);
  c->add_flag("--json", o->json,
              "Print JSON {benchmark, steps, tasks: [{task, backend, env_steps_per_s, "
              "reference_env_steps_per_s, ratio}]} (null where there is no reference)");
  c->add_option("--seed", o->seed, "Seed of the resets and the random actions (default 0)");
  c->footer(
      "Ours: reset(seed), uniform random actions (random policy reset with seed), a new episode every "
      "max_episode_steps; only the step() calls are timed (steady_clock). Reference (tasks with an MJCF in "
      "the reference folder): reference_env_steps_per_second, the Python env's logic on MuJoCo, which also "
      "times its resets and observation reads. To be fair on a noisy machine the measurements are "
      "interleaved, ours, reference, ours, reference, in two rounds of N/2 steps each, and the best round of "
      "each is reported. ratio = ours / reference; us/step = 1e6 / steps per second.");
  return {c, [o, &out, &err] { return run_bench_physics(*o, out, err); }};
}

Command register_bench_vector(CLI::App& bench, const Backends& backends, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<BenchVectorOptions>();
  CLI::App* c = bench.add_subcommand(
      "vector", "Env steps per second of a VectorEnv (N envs stepped from one call) on 1 and 2 threads, beside one env.");
  c->add_option("--task", o->task, "Task id (default FetchPush-v1)");
  c->add_option("--envs", o->envs, "Envs in the vector (default 64)")->check(CLI::Range(1, 100000));
  c->add_option("--calls", o->calls, "Timed step() calls per config and round (default 100)")
      ->check(CLI::Range(1, 1000000));
  c->add_option("--rounds", o->rounds, "Interleaved rounds (default 5)")->check(CLI::Range(1, 1000));
  c->add_option("--backend", o->backend, backends.help())->check(CLI::IsMember(backends.names));
  c->add_option("--seed", o->seed, "Seed of the resets (env i: seed + i) and of the random actions (default 0)");
  c->add_flag("--json", o->json,
              "Print JSON {benchmark, task, envs, calls, rounds, configs: {single, vector_1_thread, vector_2_threads: "
              "{env_steps_per_s, cpu_per_wall, cpu_us_per_env_step}}, vector_1_thread_over_single, vector_2_threads_over_1_thread, "
              "per_round, load_average_before/after}");
  c->footer(
      "Each round times, in an order that rotates from round to round, one env taking envs x calls steps in a "
      "plain loop, and a VectorEnv of that many envs on 1 thread and on 2 threads taking calls step() calls. All "
      "play the same pre-drawn uniform random actions and autoreset alike (the step after an episode's end is a "
      "reset), so all count the same mix of steps and resets. Reported: the median of the rounds, and the medians "
      "of the per-round ratios (on a shared machine the configs of one round see about the same load). CPU s/wall "
      "s: processor time of all the process's threads per second; CPU us/env step: that time per step, what a step "
      "costs whatever else the machine runs (the speed-up of 2 threads needs two idle cores).");
  return {c, [o, &out, &err] { return run_bench_vector(*o, out, err); }};
}

Command register_compare(CLI::App& app, const Backends& backends, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare", "The same task on several physics backends: speed, success, contacts and open-loop divergence.");
  c->add_option("--task", o->task, "Task id, or 'all' for every registered task")->required();
  c->add_option("--backends", o->backends,
                "Comma-separated backends, at least two, the first is the reference; a backend may repeat "
                "(known: " + backends.text + "; default: all of them)");
  c->add_option("--episodes", o->episodes, "Episodes per task and backend (default 5)")->check(CLI::Range(1, INT_MAX));
  c->add_option("--seed", o->seed, "Seed: episode e uses env reset(seed + e) and policy reset(seed + e) (default 0)");
  c->add_option("--policy", o->policy,
                "Policy: scripted (the task's expert; default), random, zero, or a run directory of 'goalbench "
                "train' (its trained policy on every backend: sim-to-sim transfer)");
  c->add_flag("--json", o->json,
              "Print one JSON object {tasks: [{task, backends: [{backend, env_steps_per_s, success_rate, "
              "contacts_per_step, divergence: {mean, max, per_step_mean, per_step_max}, "
              "initial_difference}]}]} instead of tables");
  c->add_option("--out", o->out_dir,
                "Also write DIR/compare.md, DIR/compare.json, DIR/divergence_<task>.csv and the plot "
                "DIR/divergence.png (scripts/plot_divergence.py with /usr/bin/python3 and matplotlib, or "
                "$GOALBENCH_PYTHON); files are written atomically");
  c->footer(
      "Per task and backend: env steps/s (only step() is timed), the success rate of the policy run closed "
      "loop on that backend (is_success of the last step), contacts per step (after each step). Divergence: "
      "the first backend's closed-loop actions are replayed open loop on every backend (the first included, "
      "a determinism check) from the same reset seeds, and the achieved goals (the gripper for Reach, the "
      "object otherwise) are compared: the Euclidean distance to the first backend's at each step t, mean "
      "and max over the episodes per t, and over all steps; initial difference: at reset (t = 0), max over "
      "the episodes.");
  return {c, [o, &out, &err] { return run_compare(*o, out, err); }};
}

Command register_train(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<TrainCommandOptions>();
  CLI::App* c = app.add_subcommand("train", "Train SAC (with or without HER) on a task; writes a run directory.");
  add_option_flags(*c, learner::train_option_table(), o->train);
  add_option_flags(*c, curriculum::curriculum_option_table(), o->curriculum);
  c->add_option("--out", o->out_dir, "Run directory to write (created; must not hold a run)")->required();
  c->add_flag("--resume", o->resume,
              "Continue the run in --out from its last checkpoint (--steps may raise the total)");
  c->add_flag("--quiet", o->quiet, "No progress display");
  add_reference_option(*c);
  c->add_option("--video-every", o->video_every,
                "Also draw RUN/videos/eval_<steps>.mp4 (640x480, one episode of the current policy from the first "
                "evaluation seed) at the first evaluation past every this many environment steps")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  c->add_option("--video-camera", o->video_camera, "Camera of those videos (default: the task's default view)");
  c->footer(
      "Cycles as in the HER baselines: each environment plays one episode, the episodes are stored, then "
      "updates-per-step x (steps collected) updates, then one Polyak step of the target critics. An evaluation "
      "(deterministic policy, eval-episodes fixed seeds) follows the cycle that reaches each multiple of "
      "eval-every and the last one; each writes a metrics.csv row and an atomic checkpoint. Same seed and envs: "
      "the same metrics.");
  return {c, [o, c, &out, &err] {
            if (c->get_option("--steps")->count() > 0) o->given_steps = o->train.steps;
            for (const auto* option : given_options(*c, learner::train_option_table()))
              o->given_train.push_back(option->name);
            for (const auto* option : given_options(*c, curriculum::curriculum_option_table()))
              o->given_curriculum.push_back(option->name);
            return run_train(*o, out, err);
          }};
}

Command register_eval(CLI::App& app, const Backends& backends, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* c = app.add_subcommand("eval", "Success rate of a trained policy (deterministic) on its task.");
  c->add_option("--run", o->run_dir, "Run directory of 'goalbench train'")->required();
  c->add_option("--episodes", o->episodes, "Episodes (default 100)")->check(CLI::Range(1, INT_MAX));
  c->add_option("--seed", o->seed,
                "Episode e resets with seed + e (default 1000000000, the training evaluations' seeds)");
  c->add_option("--backend", o->backend, "Backend (" + backends.text + "; default: the one it trained on)")
      ->check(CLI::IsMember(backends.names));
  add_reference_option(*c);
  c->add_flag("--json", o->json,
              "Print {run, task, backend, trained_on_backend, episodes, seed, success_rate, mean_return}");
  return {c, [o, &out, &err] { return run_eval(*o, out, err); }};
}

Command register_bench_learner(CLI::App& bench, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<BenchLearnerOptions>();
  CLI::App* c = bench.add_subcommand(
      "learner",
      "SAC gradient updates per second, batch 256, default networks, 25-D observation, 3-D goal, 4-D action.");
  c->add_option("--updates", o->updates, "Timed updates per round, best of 3 rounds (default 200)")
      ->check(CLI::Range(1, INT_MAX));
  c->add_flag("--json", o->json, "Print JSON {updates_per_s, mflop_per_update, gflop_per_s, ...}");
  return {c, [o, &out, &err] { return run_bench_learner(*o, out, err); }};
}

Command register_plot(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* c = app.add_subcommand(
      "plot",
      "Success rate against environment steps from run directories; runs of one configuration (all but the "
      "seed) become their mean with a 95% confidence band; the same numbers are printed as a Markdown table.");
  c->add_option("runs", o->run_dirs, "Run directories")->required()->check(CLI::ExistingDirectory);
  c->add_option("--out", o->out, "PNG (or SVG, PDF) file to write")->required();
  c->add_option("--title", o->title, "Plot title (default: the task ids)");
  c->add_option("--at", o->table_steps,
                "Environment steps of the printed table's columns: mean ± sd over seeds (default: the last step)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  c->add_option("--reach", o->reach, "The table also gives each seed's first evaluation step at this success rate")
      ->check(CLI::Range(0.0, 1.0));
  return {c, [o, &out, &err] { return run_plot(*o, out, err); }};
}

Command register_render(CLI::App& app, const Backends& backends, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* c = app.add_subcommand(
      "render", "Episodes of a task with a policy, drawn off-screen (no display, no GPU): an MP4 video or PNG frames.");
  c->add_option("--task", o->task, "Task id (see 'goalbench list')")->required();
  c->add_option("--policy", o->policy,
                "Policy: scripted (the task's expert; default), random, zero or a run directory of "
                "'goalbench train'");
  c->add_option("--episodes", o->episodes, "Number of episodes (default 1)")->check(CLI::Range(1, INT_MAX));
  c->add_option("--seed", o->seed, "Seed: episode e uses env reset(seed + e) and policy reset(seed + e) (default 0)");
  c->add_option("--out", o->out,
                "FILE.mp4 (H.264) or DIR/ (PNG frames DIR/frame_000000.png, ...); written under a "
                "temporary name and renamed when complete")
      ->required();
  c->add_option("--width", o->width, "Image width in pixels (default 640; even for MP4)");
  c->add_option("--height", o->height, "Image height in pixels (default 480; even for MP4)");
  c->add_option("--fps", o->fps,
                "Frames per second of the video (default: the task's control rate; 25 for tasks without physics time)")
      ->check(CLI::PositiveNumber);
  c->add_option("--camera", o->camera,
                "A camera of the task's scene (Fetch: default, front, side, top), or auto (frames the "
                "scene); default: the task's first camera");
  c->add_option("--lookat", o->free_camera.lookat, "Free camera: point looked at, X,Y,Z (m)")
      ->delimiter(',')
      ->expected(3);
  c->add_option("--distance", o->free_camera.distance, "Free camera: distance from the point (m)");
  c->add_option("--azimuth", o->free_camera.azimuth, "Free camera: degrees about +z (0 looks along +x)");
  c->add_option("--elevation", o->free_camera.elevation, "Free camera: degrees (negative looks down)");
  c->add_option("--backend", o->backend, backends.help())->check(CLI::IsMember(backends.names));
  c->add_option("--samples", o->samples,
                "Multisample anti-aliasing samples (default 4; 1: off, about 4 times as fast on llvmpipe)")
      ->check(CLI::Range(1, 16));
  c->add_flag("--no-shadows", o->no_shadows, "Without the shadow map (faster)");
  c->add_flag("--no-overlay", o->no_overlay,
              "No caption strip (task, episode, step, reward, success) at the top of the frames");
  c->add_flag("--json", o->json,
              "Print JSON {task, backend, policy, seed, out, width, height, fps, frames, episodes: [{return, "
              "length, success}]}");
  c->footer(
      "One frame after each reset and one after each step. --lookat/--distance/--azimuth/--elevation replace "
      "those fields of the chosen camera (MuJoCo's free camera).");
  return {c, [o, &out, &err] { return run_render(*o, out, err); }};
}

Command register_bench_render(CLI::App& bench, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<BenchRenderOptions>();
  CLI::App* c = bench.add_subcommand(
      "render", "Frames per second of the off-screen renderer, alone and with H.264 encoding into an MP4.");
  c->add_option("--task", o->task, "Task id, or 'all' for every registered task (default FetchPush-v1)");
  c->add_option("--frames", o->frames, "Timed frames per measurement (default 300)")->check(CLI::Range(1, INT_MAX));
  c->add_option("--width", o->width, "Image width (default 640)")->check(CLI::Range(2, 8192));
  c->add_option("--height", o->height, "Image height (default 480)")->check(CLI::Range(2, 8192));
  c->add_option("--camera", o->camera, "Camera (default: the task's first)");
  c->add_option("--samples", o->samples, "Multisample anti-aliasing samples (default 4; 1: off)")
      ->check(CLI::Range(1, 16));
  c->add_flag("--no-shadows", o->no_shadows, "Without the shadow map");
  c->add_flag("--json", o->json,
              "Print JSON {benchmark, width, height, frames, tasks: [{task, render_fps, "
              "render_encode_fps, render_cpu_ms_per_frame, render_encode_cpu_ms_per_frame}]}");
  c->footer(
      "The frames are the recorded states of random-action episodes; timed: restoring each state and drawing and "
      "reading back (render), and in the second measurement also colour conversion, H.264 encoding (on its own "
      "thread) and muxing (render+encode, to a temporary MP4 that is removed); not the physics. CPU ms/frame: "
      "processor time of all the process's threads.");
  return {c, [o, &out, &err] { return run_bench_render(*o, out, err); }};
}


Command register_sweep_run(CLI::App& sweep, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SweepRunOptions>();
  CLI::App* c = sweep.add_subcommand(
      "run", "Bring a sweep directory up to date: start the cells not started, resume the interrupted ones from "
             "their checkpoints, retry the failed ones; skip the finished.");
  c->add_option("file", o->file, "Sweep file (YAML; configs/ has the paper's and the suite's)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out_dir, "Sweep directory (created): DIR/sweep.json and a run directory per cell")
      ->required();
  c->add_option("--executor", o->executor, "local (a pool of processes here; default) or slurm (one sbatch array)")
      ->check(CLI::IsMember({"local", "slurm"}));
  c->add_option("--jobs", o->jobs, "local: cells at once (default: the cores / a cell's threads)")
      ->check(CLI::Range(1, 1024));
  c->add_option("--scale", o->scale, "Multiply every step budget (steps, eval_every) by this (default 1)")
      ->check(CLI::PositiveNumber);
  c->add_option("--only", o->only, "Only the cells that match key=value[,key=value...], a value may list alternatives a|b (e.g. task=FetchPush-v1|MazeA-v0,seed=1)");
  c->add_option("--retries", o->retries, "local: runs of a failed cell after its first (default 2)")
      ->check(CLI::Range(0, 100));
  c->add_option("--partition", o->partition, "slurm: sbatch --partition");
  c->add_option("--time", o->time, "slurm: sbatch --time per cell (e.g. 4:00:00)");
  c->add_option("--mem", o->mem, "slurm: sbatch --mem per cell (e.g. 4G)");
  c->add_option("--cpus", o->cpus, "slurm: sbatch --cpus-per-task (default: a cell's threads)")->check(CLI::Range(1, 1024));
  c->add_option("--throttle", o->throttle, "slurm: at most this many array tasks at once (sbatch --array=...%M)")
      ->check(CLI::Range(1, 1 << 20));
  add_reference_option(*c);
  c->footer(
      "Each cell is an ordinary run directory (as 'goalbench train' writes it) under DIR, named <task>/<key=value,...> "
      "from the options in which the cells differ; its output goes to its log.txt. Running the same command again "
      "continues the sweep; a sweep file changed so that an existing cell's options would change is refused, naming "
      "the cell (a raised step budget is allowed). Ctrl-C stops the local pool; the cells resume on the next run. "
      "Exit 0 when every cell is done, 1 when some failed, 130 when interrupted.");
  return {c, [o, &out, &err] { return run_sweep(*o, out, err); }};
}

Command register_sweep_plan(CLI::App& sweep, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SweepPlanOptions>();
  CLI::App* c = sweep.add_subcommand(
      "plan", "What a sweep costs: cells, env steps and core-hours per task family, on this machine and a cluster.");
  c->add_option("file", o->file, "Sweep file")->required()->check(CLI::ExistingFile);
  c->add_option("--costs", o->costs, "Table of measured training speeds (default: configs/costs.yaml)")
      ->check(CLI::ExistingFile);
  c->add_option("--scale", o->scale, "As sweep run's --scale")->check(CLI::PositiveNumber);
  c->add_option("--nodes", o->nodes, "Cluster nodes (default 64)")->check(CLI::Range(1, 1 << 20));
  c->add_option("--cores-per-node", o->cores_per_node, "Cores per node (default 32)")->check(CLI::Range(1, 1 << 16));
  return {c, [o, &out, &err] { return run_sweep_plan(*o, out, err); }};
}

Command register_sweep_status(CLI::App& sweep, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SweepStatusOptions>();
  CLI::App* c = sweep.add_subcommand("status", "The state of every cell of a sweep directory (and Slurm's view of it).");
  c->add_option("dir", o->dir, "Sweep directory")->required()->check(CLI::ExistingDirectory);
  return {c, [o, &out, &err] { return run_sweep_status(*o, out, err); }};
}

Command register_sweep_cell(CLI::App& sweep, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SweepCellOptions>();
  CLI::App* c = sweep.add_subcommand(
      "cell", "Run one cell of a sweep directory in this process (what the executors start; a lock keeps it single).");
  c->add_option("dir", o->dir, "Sweep directory")->required()->check(CLI::ExistingDirectory);
  c->add_option("--cell", o->cell, "The cell's name, as sweep.json lists it")->required();
  add_reference_option(*c);
  return {c, [o, &out, &err] { return run_sweep_cell_command(*o, out, err); }};
}

Command register_report(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* c = app.add_subcommand(
      "report", "The figure grid, the tables and index.html of sweeps or folders of run directories.");
  c->add_option("dirs", o->dirs, "Sweep directories, or folders holding run directories (e.g. results/suite)")
      ->required()
      ->check(CLI::ExistingDirectory);
  c->add_option("--out", o->out_dir, "Folder to write: grid.png, grid.svg, curves.csv, summary.md/.csv, comparisons.md/.csv, index.html")
      ->required();
  c->add_option("--at", o->table_steps, "Also tabulate success at these environment steps")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  c->add_option("--reach", o->reach, "The table gives each seed's first step at this success (default 0.9)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--title", o->title, "Title of the figure and the page");
  c->add_option("--anchors", o->anchors, "Published success levels by task and budget (default: configs/anchors.yaml)")
      ->check(CLI::ExistingFile);
  c->footer(
      "Runs agreeing in everything but the seed and the step budget are one configuration: mean success over seeds "
      "with a 95% Student-t interval. Comparisons: VDIFF-R against HER (random) and each -R method against the same "
      "method without resampling, and each backend against bullet where configurations differ in the backend alone: "
      "the difference of success at the budget with a 95% Welch interval. Tasks with "
      "anchors also get the zero-action policy's success (under each run's evaluation) and the anchors at the "
      "budget, with their sources. Cells a sweep.json lists without metrics are reported missing. Drawn by scripts/report.py (python3 with matplotlib).");
  return {c, [o, &out, &err] { return run_report(*o, out, err); }};
}

}  // namespace

int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  try {
    CLI::App app{
        "goalbench: goal-conditioned RL on Bullet: the Fetch, Shadow-hand, Panda and maze tasks, SAC with HER, goal "
        "curricula, off-screen video, and a MuJoCo backend to compare with.",
        "goalbench"};
    app.require_subcommand(1);
    app.footer(
        "Run 'goalbench <command> --help' for the options of a command.\n"
        "Exit status: 0 done; 1 an error while running (an unreadable or malformed file, a run directory in use by "
        "another process or that --resume would overwrite, a replay that diverges under rollout --check); 2 a usage "
        "error (a bad or missing option, NaN or an infinity for a number, a negative unsigned number, a flag and "
        "its negation together, a train --resume flag that contradicts the run's config.json).");
    // Before the option tables and the backend lists are first built: they list "reference".
    reference::register_reference_backend();
    // Rollout, train and eval run any env backend; bench physics, compare and render need a physics world.
    const Backends physics_backends(physics::backend_names()), env_backends(tasks::env_backend_names());
    // In the order of 'goalbench --help'.
    std::vector<Command> commands;
    commands.push_back(register_list(app, out));
    commands.push_back(register_rollout(app, env_backends, out, err));
    CLI::App* bench = app.add_subcommand("bench", "Benchmarks.");
    bench->require_subcommand(1);
    commands.push_back(register_bench_physics(*bench, physics_backends, out, err));
    commands.push_back(register_bench_vector(*bench, env_backends, out, err));
    commands.push_back(register_compare(app, physics_backends, out, err));
    commands.push_back(register_train(app, out, err));
    commands.push_back(register_eval(app, env_backends, out, err));
    commands.push_back(register_bench_learner(*bench, out, err));
    commands.push_back(register_plot(app, out, err));
    commands.push_back(register_render(app, physics_backends, out, err));
    commands.push_back(register_bench_render(*bench, out, err));
    CLI::App* sweep = app.add_subcommand("sweep", "Sweeps over training options: tasks x methods x seeds ...");
    sweep->require_subcommand(1);
    commands.push_back(register_sweep_run(*sweep, out, err));
    commands.push_back(register_sweep_status(*sweep, out, err));
    commands.push_back(register_sweep_plan(*sweep, out, err));
    commands.push_back(register_sweep_cell(*sweep, out, err));
    commands.push_back(register_report(app, out, err));
    refuse_non_finite_and_negative_numbers(app);

    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e, out, err);  // --help
      err << "goalbench: error: " << one_line(e.what()) << " (run '" << command_path(app) << " --help')\n";
      return 2;
    }
    for (const Command& command : commands)
      if (*command.app) return command.run();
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
