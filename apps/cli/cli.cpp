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
    CLI::App app{"goalbench: goal-conditioned RL on Bullet: the Fetch, Shadow-hand, Panda and maze tasks, SAC with HER, goal curricula, off-screen video, and a MuJoCo backend to compare with.", "goalbench"};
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
        rollout->add_option("--policy", rollout_options.policy,
                            "Policy: random, zero, scripted (the task's expert) or a run directory of 'goalbench train'");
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
                        "Policy: scripted (the task's expert; default), random, zero, or a run directory of 'goalbench "
                        "train' (its trained policy on every backend: sim-to-sim transfer)");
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

    // ---- train ----
    TrainCommandOptions train_options;
    learner::TrainOptions& t = train_options.train;
    CLI::App* train = app.add_subcommand("train", "Train SAC (with or without HER) on a task; writes a run directory.");
    train->add_option("--task", t.task, "Task id (see 'goalbench list'); required unless --resume");
    train->add_flag("--her,!--no-her", t.her, "Hindsight Experience Replay, 'future' strategy (default on)");
    train->add_option("--her-k", t.her_k, "HER relabels with probability 1 - 1/(1+k) (default 4)")->check(CLI::PositiveNumber);
    CLI::Option* steps_opt = train->add_option("--steps", t.steps, "Environment steps in all (default 10000)")
                                 ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
    train->add_option("--seed", t.seed, "Seed of the run: networks, exploration, resets, batches (default 0)");
    train->add_option("--out", train_options.out_dir, "Run directory to write (created; must not hold a run)")->required();
    train->add_option("--envs", t.envs, "Environments collecting in parallel threads (default 2)")->check(CLI::Range(1, 256));
    train->add_option("--updates-per-step", t.updates_per_step,
                      "Gradient updates per environment step (default 0.4, the HER baselines' 40 per 2 x 50 steps)")
        ->check(CLI::NonNegativeNumber);
    train->add_option("--eval-every", t.eval_every, "Environment steps between evaluations (default 2000)")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
    train->add_option("--eval-episodes", t.eval_episodes, "Episodes per evaluation (default 20)")->check(CLI::Range(1, 100000));
    train->add_option("--eval-seed", t.eval_seed, "Evaluation episode i resets with this + i (default 1000000000)");
    train->add_option("--batch-size", t.batch_size, "Transitions per gradient update (default 256)")->check(CLI::Range(1, 1 << 20));
    train->add_option("--buffer", t.buffer_capacity, "Replay buffer capacity in transitions (default 1000000)")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 34));
    CLI::Option* gamma_opt = train->add_option("--gamma", t.sac.gamma, "Discount (default 1 - 1/episode length)")
                                 ->check(CLI::Range(0.0, 0.9999999));
    train->add_option("--polyak", t.sac.polyak, "Target <- polyak target + (1 - polyak) online, at each target update (default 0.95)")
        ->check(CLI::Range(0.0, 0.9999999));
    train->add_option("--target-update-every", t.target_update_every,
                      "Gradient updates between target updates; 0: one per cycle, after its updates (default 0, the HER "
                      "baselines; 1 is Stable-Baselines' SAC)")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
    train->add_option("--action-l2", t.sac.action_l2,
                      "Weight of mean(a^2) in the actor's loss (the HER baselines' action_l2 = 1; default 0)")
        ->check(CLI::NonNegativeNumber);
    train->add_option("--lr", t.sac.critic_learning_rate, "Adam learning rate of the critics (default 1e-3)")->check(CLI::PositiveNumber);
    train->add_option("--actor-lr", t.sac.actor_learning_rate, "Adam learning rate of the actor (default 1e-3)")->check(CLI::PositiveNumber);
    train->add_option("--hidden", t.sac.hidden, "Hidden layer sizes (default 256 256 256)")->expected(1, 16)->check(CLI::Range(1, 1 << 16));
    train->add_option("--backend", t.backend, "Physics backend (" + backends_text + "; default " + backends.front() + ")")
        ->check(CLI::IsMember(backends));
    bool terminate_flag = false;
    CLI::Option* terminate_opt = train->add_flag("--terminate-on-success,!--no-terminate-on-success", terminate_flag,
                                                 "End episodes at the first success (default: the task's setting)");
    train->add_flag("!--no-buffer-checkpoint", t.checkpoint_buffer,
                    "Leave the replay buffer out of checkpoint.bin (smaller; a resume then starts with an empty buffer)");
    train->add_option("--random-actions", t.random_action_prob,
                      "Probability that a training step takes a uniform random action instead of the policy's (the HER "
                      "baselines' random_eps; default 0)")
        ->check(CLI::Range(0.0, 1.0));
    train->add_option("--replay-priority", t.replay_priority,
                      "How SAC's batches pick episodes: uniform (default), or energy (energy-based prioritisation, Zhao "
                      "& Tresp 2018: in proportion to the energy the object gains, the goal's first three coordinates "
                      "taken as its position)")
        ->check(CLI::IsMember({"uniform", "energy"}));
    train->add_option("--energy-clip", t.energy_clip, "Energy-based replay: the clip of each step's energy gain (default 0.5)")
        ->check(CLI::PositiveNumber);
    train->add_flag("--drop-goal-switches", t.drop_goal_switches,
                    "Never train on the step at which a new goal took effect (an ablation: with the goal stored per "
                    "step those transitions are correct)");
    curriculum::CurriculumOptions& c = train_options.curriculum;
    train->add_option("--method", c.method,
                      "Goal curriculum: random (one uniform goal per episode; default), random-r (a new uniform goal every "
                      "R steps; the paper's HER-R with --her), vds, vds-r, vdiff, vdiff-r (-r: continuous goal sampling with "
                      "selective resampling)")
        ->check(CLI::IsMember(curriculum::method_names()));
    train->add_option("--resample-every", c.resample_every, "R: steps between resampling points (default 0.2 x episode length)")
        ->check(CLI::Range(1, 1 << 20));
    train->add_option("--candidates", c.candidates, "Goals scored per choice (default 1000)")->check(CLI::Range(1, 1 << 20));
    train->add_option("--fit-rate", c.fit_rate, "VDIFF: the lagged critics re-sync every F training episodes (default 10)")
        ->check(CLI::Range(1, 1 << 30));
    train->add_option("--alp-after", c.alp_after, "VDIFF: max(LP, 0) for the first M episodes, then |LP| (default 500)")
        ->check(CLI::Range(0, 1 << 30));
    train->add_option("--lp-values", c.lp_values, "VDIFF: LP from the target critics (default) or the online ones (ablation)")
        ->check(CLI::IsMember({"target", "online"}));
    train->add_option("--ensemble", c.ensemble, "VDS: Q-functions in the ensemble (default 3)")->check(CLI::Range(2, 64));
    train->add_flag("--resume", train_options.resume, "Continue the run in --out from its last checkpoint (--steps may raise the total)");
    train->add_flag("--quiet", train_options.quiet, "No progress display");
    train->add_option("--video-every", train_options.video_every,
                      "Also draw RUN/videos/eval_<steps>.mp4 (640x480, one episode of the current policy from the first "
                      "evaluation seed) at the first evaluation past every this many environment steps")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
    train->add_option("--video-camera", train_options.video_camera, "Camera of those videos (default: the task's default view)");
    train->footer(
        "Cycles as in the HER baselines: each environment plays one episode, the episodes are stored, then "
        "updates-per-step x (steps collected) updates, then one Polyak step of the target critics. An evaluation "
        "(deterministic policy, eval-episodes fixed seeds) follows the cycle that reaches each multiple of "
        "eval-every and the last one; each writes a metrics.csv row and an atomic checkpoint. Same seed and envs: "
        "the same metrics.");

    // ---- eval ----
    EvalOptions eval_options;
    CLI::App* eval = app.add_subcommand("eval", "Success rate of a trained policy (deterministic) on its task.");
    eval->add_option("--run", eval_options.run_dir, "Run directory of 'goalbench train'")->required();
    eval->add_option("--episodes", eval_options.episodes, "Episodes (default 100)")->check(CLI::Range(1, INT_MAX));
    eval->add_option("--seed", eval_options.seed, "Episode e resets with seed + e (default 1000000000, the training evaluations' seeds)");
    eval->add_option("--backend", eval_options.backend, "Physics backend (default: the one it trained on)")
        ->check(CLI::IsMember(backends));
    eval->add_flag("--json", eval_options.json, "Print {run, task, backend, trained_on_backend, episodes, seed, success_rate, mean_return}");

    // ---- bench learner ----
    BenchLearnerOptions bench_learner_options;
    CLI::App* learner_cmd = bench->add_subcommand(
        "learner", "SAC gradient updates per second, batch 256, default networks, 25-D observation, 3-D goal, 4-D action.");
    learner_cmd->add_option("--updates", bench_learner_options.updates, "Timed updates per round, best of 3 rounds (default 200)")
        ->check(CLI::Range(1, INT_MAX));
    learner_cmd->add_flag("--json", bench_learner_options.json, "Print JSON {updates_per_s, mflop_per_update, gflop_per_s, ...}");

    // ---- plot ----
    PlotOptions plot_options;
    CLI::App* plot = app.add_subcommand(
        "plot", "Success rate against environment steps from run directories; runs of one configuration (all but the "
                "seed) become their mean with a 95% confidence band; the same numbers are printed as a Markdown table.");
    plot->add_option("runs", plot_options.run_dirs, "Run directories")->required()->check(CLI::ExistingDirectory);
    plot->add_option("--out", plot_options.out, "PNG (or SVG, PDF) file to write")->required();
    plot->add_option("--title", plot_options.title, "Plot title (default: the task ids)");
    plot->add_option("--at", plot_options.table_steps,
                     "Environment steps of the printed table's columns: mean ± sd over seeds (default: the last step)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    plot->add_option("--reach", plot_options.reach, "The table also gives each seed's first evaluation step at this success rate")
        ->check(CLI::Range(0.0, 1.0));

    // ---- render, bench render ----
    RenderCommandOptions render_options;
    CLI::App* render_cmd = app.add_subcommand(
        "render", "Episodes of a task with a policy, drawn off-screen (no display, no GPU): an MP4 video or PNG frames.");
    render_cmd->add_option("--task", render_options.task, "Task id (see 'goalbench list')")->required();
    render_cmd->add_option("--policy", render_options.policy,
                           "Policy: scripted (the task's expert; default), random, zero or a run directory of "
                           "'goalbench train'");
    render_cmd->add_option("--episodes", render_options.episodes, "Number of episodes (default 1)")
        ->check(CLI::Range(1, INT_MAX));
    render_cmd->add_option("--seed", render_options.seed,
                           "Seed: episode e uses env reset(seed + e) and policy reset(seed + e) (default 0)");
    render_cmd->add_option("--out", render_options.out,
                           "FILE.mp4 (H.264) or DIR/ (PNG frames DIR/frame_000000.png, ...); written under a "
                           "temporary name and renamed when complete")
        ->required();
    render_cmd->add_option("--width", render_options.width, "Image width in pixels (default 640; even for MP4)");
    render_cmd->add_option("--height", render_options.height, "Image height in pixels (default 480; even for MP4)");
    render_cmd->add_option("--fps", render_options.fps, "Frames per second of the video (default: the task's control rate; 25 for tasks without physics time)")
        ->check(CLI::PositiveNumber);
    render_cmd->add_option("--camera", render_options.camera,
                           "A camera of the task's scene (Fetch: default, front, side, top), or auto (frames the "
                           "scene); default: the task's first camera");
    render_cmd->add_option("--lookat", render_options.free_camera.lookat, "Free camera: point looked at, X,Y,Z (m)")
        ->delimiter(',')
        ->expected(3);
    render_cmd->add_option("--distance", render_options.free_camera.distance, "Free camera: distance from the point (m)");
    render_cmd->add_option("--azimuth", render_options.free_camera.azimuth,
                           "Free camera: degrees about +z (0 looks along +x)");
    render_cmd->add_option("--elevation", render_options.free_camera.elevation,
                           "Free camera: degrees (negative looks down)");
    render_cmd->add_option("--backend", render_options.backend, "Physics backend (" + backends_text + "; default " +
                                                                     backends.front() + ")")
        ->check(CLI::IsMember(backends));
    render_cmd->add_option("--samples", render_options.samples,
                           "Multisample anti-aliasing samples (default 4; 1: off, about 4 times as fast on llvmpipe)")
        ->check(CLI::Range(1, 16));
    render_cmd->add_flag("--no-shadows", render_options.no_shadows, "Without the shadow map (faster)");
    render_cmd->add_flag("--no-overlay", render_options.no_overlay,
                         "No caption strip (task, episode, step, reward, success) at the top of the frames");
    render_cmd->add_flag("--json", render_options.json,
                         "Print JSON {task, backend, policy, seed, out, width, height, fps, frames, episodes: [{return, "
                         "length, success}]}");
    render_cmd->footer(
        "One frame after each reset and one after each step. --lookat/--distance/--azimuth/--elevation replace "
        "those fields of the chosen camera (MuJoCo's free camera).");

    BenchRenderOptions bench_render_options;
    CLI::App* render_bench_cmd = bench->add_subcommand(
        "render", "Frames per second of the off-screen renderer, alone and with H.264 encoding into an MP4.");
    render_bench_cmd->add_option("--task", bench_render_options.task,
                                 "Task id, or 'all' for every registered task (default FetchPush-v1)");
    render_bench_cmd->add_option("--frames", bench_render_options.frames, "Timed frames per measurement (default 300)")
        ->check(CLI::Range(1, INT_MAX));
    render_bench_cmd->add_option("--width", bench_render_options.width, "Image width (default 640)")
        ->check(CLI::Range(2, 8192));
    render_bench_cmd->add_option("--height", bench_render_options.height, "Image height (default 480)")
        ->check(CLI::Range(2, 8192));
    render_bench_cmd->add_option("--camera", bench_render_options.camera, "Camera (default: the task's first)");
    render_bench_cmd->add_option("--samples", bench_render_options.samples, "Multisample anti-aliasing samples (default 4; 1: off)")
        ->check(CLI::Range(1, 16));
    render_bench_cmd->add_flag("--no-shadows", bench_render_options.no_shadows, "Without the shadow map");
    render_bench_cmd->add_flag("--json", bench_render_options.json,
                               "Print JSON {benchmark, width, height, frames, tasks: [{task, render_fps, "
                               "render_encode_fps, render_cpu_ms_per_frame, render_encode_cpu_ms_per_frame}]}");
    render_bench_cmd->footer(
        "The frames are the recorded states of random-action episodes; timed: restoring each state and drawing and "
        "reading back (render), and in the second measurement also colour conversion, H.264 encoding (on its own "
        "thread) and muxing (render+encode, to a temporary MP4 that is removed); not the physics. CPU ms/frame: "
        "processor time of all the process's threads.");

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
    if (*train) {
      train_options.steps_given = steps_opt->count() > 0;
      if (gamma_opt->count() > 0) t.gamma_set = true;
      if (terminate_opt->count() > 0) t.terminate_on_success = terminate_flag;
      return run_train(train_options, out, err);
    }
    if (*eval) return run_eval(eval_options, out, err);
    if (*learner_cmd) return run_bench_learner(bench_learner_options, out, err);
    if (*plot) return run_plot(plot_options, out, err);
    if (*render_cmd) return run_render(render_options, out, err);
    if (*render_bench_cmd) return run_bench_render(bench_render_options, out, err);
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
