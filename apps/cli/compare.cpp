// goalbench compare: the same task on several physics backends, side by side.
//
// Per task and backend: env steps per second, the policy's success rate (closed loop on that
// backend), contacts per step, and the open-loop divergence from the first backend: the first
// backend's closed-loop actions are replayed on every backend from the same reset seeds, and the
// achieved goals are compared step by step (the gripper position for Reach, the object's pose for
// the object tasks), and so are the poses of the scene's moving bodies (the objects): position in
// metres and orientation in radians, which a 7-D position-and-quaternion goal mixes. The first
// backend replays its own actions too, which checks determinism.
#include "commands.hpp"

#include "goalbench/io/atomic_file.hpp"
#include "goalbench/physics/world.hpp"
#include "goalbench/tasks/episode.hpp"
#include "goalbench/tasks/registry.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <system_error>

#ifndef GOALBENCH_SCRIPTS_DIR
#error "GOALBENCH_SCRIPTS_DIR must be defined (apps/CMakeLists.txt)"
#endif

namespace goalbench::cli {
namespace {

namespace fs = std::filesystem;

std::string join(const std::vector<std::string>& names, const char* sep = ", ") {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : sep) + n;
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// The --backends list, checked against the backends of this build (usage errors: exit 2).
std::vector<std::string> parse_backends(const std::string& text) {
  const std::vector<std::string> known = physics::backend_names();
  std::vector<std::string> names;
  if (text.empty()) {
    names = known;
    if (names.size() < 2)
      throw UsageError("compare needs at least two backends, and this build knows only " + join(known) +
                       " (use --backends, e.g. --backends " + known.front() + "," + known.front() +
                       " to check determinism)");
    return names;
  }
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    item = trim(item);
    if (item.empty()) throw UsageError("--backends '" + text + "' has an empty backend name (known: " + join(known) + ")");
    if (std::find(known.begin(), known.end(), item) == known.end())
      throw UsageError("unknown backend '" + item + "' in --backends (known: " + join(known) + ")");
    names.push_back(item);
  }
  if (!text.empty() && text.back() == ',')
    throw UsageError("--backends '" + text + "' has an empty backend name (known: " + join(known) + ")");
  if (names.size() < 2)
    throw UsageError("--backends needs at least two backends to compare (got " + std::to_string(names.size()) + ": " +
                     join(names) + "; known: " + join(known) + ")");
  return names;
}

// Column labels: the backend name, made unique by its position when a name repeats.
std::vector<std::string> unique_labels(const std::vector<std::string>& names) {
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto n = std::count(names.begin(), names.end(), names[i]);
    labels.push_back(n > 1 ? names[i] + "_" + std::to_string(i + 1) : names[i]);
  }
  return labels;
}

// The scene's moving bodies: the objects of the object tasks.
std::vector<int> moving_bodies(const physics::Scene& scene) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < scene.bodies.size(); ++i)
    if (!scene.bodies[i].is_static) ids.push_back(static_cast<int>(i));
  return ids;
}

std::vector<physics::Pose> body_poses(const physics::World& world, const std::vector<int>& bodies) {
  std::vector<physics::Pose> poses;
  for (int b : bodies) poses.push_back(world.frame_pose(physics::FrameRef::of_body(b)));
  return poses;
}

// One recorded episode of the first backend: its actions, and the achieved goal and the moving
// bodies' poses after reset (index 0) and after each step (index t).
struct Recording {
  std::vector<tasks::Vector> actions;
  std::vector<tasks::Vector> achieved;
  std::vector<std::vector<physics::Pose>> objects;
};

// One distance's statistics over the replayed episodes.
struct Divergence {
  std::vector<double> per_step_mean, per_step_max;  // index t: 0 = at reset, t = after step t
  std::vector<int> per_step_episodes;               // episodes that reach t
  double mean = 0.0, max = 0.0;                     // over every step t >= 1 of every episode
  double initial_difference = 0.0;                  // max over episodes at t = 0
};

// distances[e][t]: episode e, after step t (t = 0: at reset).
Divergence summarize(const std::vector<std::vector<double>>& distances) {
  Divergence r;
  std::size_t length = 0;
  for (const auto& d : distances) length = std::max(length, d.size());
  r.per_step_mean.assign(length, 0.0);
  r.per_step_max.assign(length, 0.0);
  r.per_step_episodes.assign(length, 0);
  double sum = 0.0;
  long long count = 0;
  for (const auto& d : distances) {
    for (std::size_t t = 0; t < d.size(); ++t) {
      r.per_step_mean[t] += d[t];
      r.per_step_max[t] = std::max(r.per_step_max[t], d[t]);
      ++r.per_step_episodes[t];
      if (t == 0) {
        r.initial_difference = std::max(r.initial_difference, d[t]);
      } else {
        sum += d[t];
        ++count;
        r.max = std::max(r.max, d[t]);
      }
    }
  }
  for (std::size_t t = 0; t < length; ++t)
    if (r.per_step_episodes[t] > 0) r.per_step_mean[t] /= r.per_step_episodes[t];
  r.mean = count > 0 ? sum / static_cast<double>(count) : 0.0;
  return r;
}

struct BackendResult {
  std::string backend;
  std::string label;
  bool reference = false;
  long long steps = 0;
  double steps_per_s = 0.0;
  double success_rate = 0.0;
  double contacts_per_step = 0.0;
  Divergence goal;                              // of the achieved goal
  bool has_objects = false;                     // the scene has moving bodies
  Divergence object_position, object_rotation;  // the largest over the moving bodies: m, rad
};

struct TaskResult {
  std::string task;
  std::vector<BackendResult> backends;
};

// Times each step() and counts contacts after it; the first backend also records the episode.
class ClosedLoopObserver final : public tasks::EpisodeObserver {
 public:
  using Clock = std::chrono::steady_clock;
  ClosedLoopObserver(const std::vector<int>& objects, Recording* record) : objects_(objects), record_(record) {}
  void episode_started(const tasks::Env& env, const tasks::Observation& obs) override {
    if (!record_) return;
    record_->achieved.push_back(obs.achieved_goal);
    record_->objects.push_back(body_poses(env.world(), objects_));
  }
  void before_step(const tasks::Env&, int, const tasks::Observation&, const tasks::Vector&) override { t0_ = Clock::now(); }
  void after_step(const tasks::Env& env, int, const tasks::Vector& action, const tasks::StepResult& r) override {
    stepping += Clock::now() - t0_;
    ++steps;
    contacts += static_cast<long long>(env.world().contacts().size());
    if (!record_) return;
    record_->actions.push_back(action);
    record_->achieved.push_back(r.observation.achieved_goal);
    record_->objects.push_back(body_poses(env.world(), objects_));
  }

  Clock::duration stepping{};
  long long steps = 0, contacts = 0;

 private:
  const std::vector<int>& objects_;
  Recording* record_;
  Clock::time_point t0_;
};

using Clock = std::chrono::steady_clock;

// Closed loop on one backend: timing, success and contacts; the first backend also records.
void closed_loop(tasks::Env& env, tasks::Policy& policy, const CompareOptions& o, BackendResult& result,
                 std::vector<Recording>* record) {
  Clock::duration stepping{};
  long long steps = 0, contacts = 0;
  int successes = 0;
  const std::vector<int> objects = moving_bodies(env.world().scene());
  for (int e = 0; e < o.episodes; ++e) {
    Recording rec;
    ClosedLoopObserver observer(objects, record ? &rec : nullptr);
    const tasks::EpisodeResult r = tasks::run_episode(env, policy, o.seed + static_cast<std::uint64_t>(e), &observer);
    stepping += observer.stepping;
    steps += observer.steps;
    contacts += observer.contacts;
    successes += r.success ? 1 : 0;
    if (record) record->push_back(std::move(rec));
  }
  const double seconds = std::chrono::duration<double>(stepping).count();
  result.steps = steps;
  result.steps_per_s = seconds > 0.0 ? static_cast<double>(steps) / seconds : std::numeric_limits<double>::infinity();
  result.success_rate = static_cast<double>(successes) / o.episodes;
  result.contacts_per_step = steps > 0 ? static_cast<double>(contacts) / static_cast<double>(steps) : 0.0;
}

// The largest position (m) and orientation (rad) differences between two sets of body poses.
std::pair<double, double> pose_differences(const std::vector<physics::Pose>& a, const std::vector<physics::Pose>& b) {
  double position = 0.0, rotation = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    position = std::max(position, (a[i].position - b[i].position).norm());
    // Identical orientations are 0 exactly (the product with the conjugate leaves ~1e-17).
    if (a[i].orientation.coeffs() != b[i].orientation.coeffs())
      rotation = std::max(rotation, a[i].orientation.angularDistance(b[i].orientation));
  }
  return {position, rotation};
}

// The distance of each state's achieved goal and moving bodies' poses to the recording's.
class DivergenceObserver final : public tasks::EpisodeObserver {
 public:
  DivergenceObserver(const Recording& rec, const std::vector<int>& objects, std::vector<double>& goal,
                     std::vector<double>& position, std::vector<double>& rotation)
      : rec_(rec), objects_(objects), goal_(goal), position_(position), rotation_(rotation) {}
  void episode_started(const tasks::Env& env, const tasks::Observation& obs) override { compare(env, 0, obs); }
  void after_step(const tasks::Env& env, int t, const tasks::Vector&, const tasks::StepResult& r) override {
    compare(env, static_cast<std::size_t>(t) + 1, r.observation);
  }

 private:
  void compare(const tasks::Env& env, std::size_t t, const tasks::Observation& obs) {
    goal_.push_back((obs.achieved_goal - rec_.achieved[t]).norm());
    const auto [dp, dr] = pose_differences(body_poses(env.world(), objects_), rec_.objects[t]);
    position_.push_back(dp);
    rotation_.push_back(dr);
  }
  const Recording& rec_;
  const std::vector<int>& objects_;
  std::vector<double>&goal_, &position_, &rotation_;
};

// Open loop: replays the recorded actions from the same seeds and compares the achieved goals and
// the moving bodies' poses.
void replay(tasks::Env& env, const CompareOptions& o, const std::vector<Recording>& recordings, BackendResult& result) {
  const bool terminate = env.terminate_on_success();
  env.set_terminate_on_success(false);  // every recorded action is replayed
  const std::vector<int> objects = moving_bodies(env.world().scene());
  std::vector<std::vector<double>> goal, position, rotation;
  for (int e = 0; e < o.episodes; ++e) {
    const Recording& rec = recordings[static_cast<std::size_t>(e)];
    std::vector<double> g, p, r;
    DivergenceObserver observer(rec, objects, g, p, r);
    tasks::replay_actions(env, rec.actions, o.seed + static_cast<std::uint64_t>(e), &observer);
    goal.push_back(std::move(g));
    position.push_back(std::move(p));
    rotation.push_back(std::move(r));
  }
  env.set_terminate_on_success(terminate);
  result.goal = summarize(goal);
  result.has_objects = !objects.empty();
  if (result.has_objects) {
    result.object_position = summarize(position);
    result.object_rotation = summarize(rotation);
  }
}

TaskResult compare_task(const std::string& id, const std::vector<std::string>& backends,
                        const std::vector<std::string>& labels, const CompareOptions& o) {
  TaskResult task{id, {}};
  std::vector<Recording> recordings;
  for (std::size_t b = 0; b < backends.size(); ++b) {
    tasks::EnvOptions env_options;
    env_options.backend = backends[b];
    const auto env = tasks::make_env(id, env_options);
    const auto policy = make_policy(o.policy, env->spec());
    BackendResult result;
    result.backend = backends[b];
    result.label = labels[b];
    result.reference = b == 0;
    closed_loop(*env, *policy, o, result, b == 0 ? &recordings : nullptr);
    replay(*env, o, recordings, result);
    task.task = env->spec().id;
    task.backends.push_back(std::move(result));
  }
  return task;
}

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json divergence_json(const Divergence& d) {
  return {{"mean", d.mean}, {"max", d.max}, {"per_step_mean", d.per_step_mean}, {"per_step_max", d.per_step_max}};
}

nlohmann::ordered_json object_divergence_json(const Divergence& d) {
  nlohmann::ordered_json j = divergence_json(d);
  j["initial_difference"] = d.initial_difference;
  return j;
}

nlohmann::ordered_json to_json(const std::vector<TaskResult>& results, const std::vector<std::string>& backends,
                               const CompareOptions& o) {
  nlohmann::ordered_json j;
  j["policy"] = o.policy;
  j["episodes"] = o.episodes;
  j["seed"] = o.seed;
  j["backends"] = backends;
  j["reference_backend"] = backends.front();
  j["divergence_metric"] =
      "Euclidean distance between the achieved goal on the backend and on the reference backend, replaying the "
      "reference's closed-loop actions open loop from the same reset seeds; per_step index t: 0 = at reset, t = "
      "after step t; mean/max over every step t >= 1; initial_difference = max over episodes at t = 0. "
      "object_divergence (tasks with moving bodies): the same statistics of the largest position difference (m) "
      "and orientation difference (rad) over the moving bodies";
  j["tasks"] = nlohmann::ordered_json::array();
  for (const TaskResult& t : results) {
    nlohmann::ordered_json jt;
    jt["task"] = t.task;
    jt["backends"] = nlohmann::ordered_json::array();
    for (const BackendResult& b : t.backends) {
      nlohmann::ordered_json jb;
      jb["backend"] = b.backend;
      jb["reference"] = b.reference;
      jb["env_steps"] = b.steps;
      jb["env_steps_per_s"] = number(b.steps_per_s);
      jb["success_rate"] = b.success_rate;
      jb["contacts_per_step"] = b.contacts_per_step;
      jb["divergence"] = divergence_json(b.goal);
      jb["initial_difference"] = b.goal.initial_difference;
      if (b.has_objects) {
        jb["object_divergence"] = {{"position", object_divergence_json(b.object_position)},
                                   {"rotation", object_divergence_json(b.object_rotation)}};
      }
      jt["backends"].push_back(std::move(jb));
    }
    j["tasks"].push_back(std::move(jt));
  }
  return j;
}

// Distances in metres: 0 exactly prints as 0, the rest with four significant digits.
std::string metres(double v) {
  if (v == 0.0) return "0";
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

const std::vector<std::string> kHeader = {"backend",  "steps/s", "success",      "contacts/step", "div mean",
                                          "div max",  "initial diff", "obj pos mean", "obj rot mean"};

std::vector<std::vector<std::string>> table_rows(const TaskResult& t) {
  std::vector<std::vector<std::string>> rows;
  for (const BackendResult& b : t.backends)
    rows.push_back({b.label + (b.reference ? " (ref)" : ""), fixed(b.steps_per_s, 0), fixed(b.success_rate, 2),
                    fixed(b.contacts_per_step, 2), metres(b.goal.mean), metres(b.goal.max),
                    metres(b.goal.initial_difference), b.has_objects ? metres(b.object_position.mean) : "-",
                    b.has_objects ? metres(b.object_rotation.mean) : "-"});
  return rows;
}

std::string summary_line(const CompareOptions& o, const std::vector<std::string>& backends) {
  return "policy " + o.policy + ", " + std::to_string(o.episodes) + " episode" + (o.episodes == 1 ? "" : "s") +
         " (reset seeds " + std::to_string(o.seed) + ".." + std::to_string(o.seed + static_cast<std::uint64_t>(o.episodes) - 1) +
         "), backends " + join(backends, ",");
}

const char* kNotes =
    "steps/s: env step() calls only. success: is_success of the last step, the policy closed loop on that\n"
    "backend. div: distance between the achieved goals (gripper for Reach, object otherwise) on that\n"
    "backend and on the reference (ref) backend, replaying the reference's actions open loop from the same\n"
    "reset seeds; mean and max over all steps of all episodes (the reference's own replay checks\n"
    "determinism). initial diff: at reset, max over episodes. obj pos / obj rot: the same replay's largest\n"
    "position (m) and orientation (rad) difference over the scene's moving bodies, mean over all steps.\n";

void print_text(std::ostream& out, const std::vector<TaskResult>& results, const CompareOptions& o,
                const std::vector<std::string>& backends) {
  out << "compare: " << summary_line(o, backends) << '\n';
  for (const TaskResult& t : results) {
    std::vector<std::vector<std::string>> table{kHeader};
    for (auto& row : table_rows(t)) table.push_back(std::move(row));
    out << '\n' << t.task << '\n';
    print_aligned(out, table);
  }
  out << '\n' << kNotes;
}

std::string markdown(const std::vector<TaskResult>& results, const CompareOptions& o,
                     const std::vector<std::string>& backends) {
  std::ostringstream md;
  md << "# goalbench compare\n\n" << summary_line(o, backends) << ".\n";
  for (const TaskResult& t : results) {
    md << "\n## " << t.task << "\n\n|";
    for (const auto& h : kHeader) md << ' ' << h << " |";
    md << "\n|";
    for (std::size_t c = 0; c < kHeader.size(); ++c) md << (c == 0 ? " --- |" : " ---: |");
    md << '\n';
    for (const auto& row : table_rows(t)) {
      md << '|';
      for (const auto& cell : row) md << ' ' << cell << " |";
      md << '\n';
    }
  }
  md << '\n' << kNotes;
  return md.str();
}

std::string divergence_csv(const TaskResult& t) {
  std::ostringstream csv;
  csv << std::setprecision(17) << 't';
  std::size_t length = 0;
  for (const BackendResult& b : t.backends) {
    csv << ',' << b.label << "_mean," << b.label << "_max";
    length = std::max(length, b.goal.per_step_mean.size());
  }
  csv << '\n';
  for (std::size_t i = 0; i < length; ++i) {
    csv << i;
    for (const BackendResult& b : t.backends) {
      if (i < b.goal.per_step_mean.size() && b.goal.per_step_episodes[i] > 0) {
        csv << ',' << b.goal.per_step_mean[i] << ',' << b.goal.per_step_max[i];
      } else {
        csv << ",,";
      }
    }
    csv << '\n';
  }
  return csv.str();
}

std::string file_safe(const std::string& id) {
  std::string s = id;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

}  // namespace

int run_compare(const CompareOptions& o, std::ostream& out, std::ostream& err) {
  if (o.episodes < 1) throw UsageError("--episodes must be at least 1");
  const std::vector<std::string> backends = parse_backends(o.backends);
  const std::vector<std::string> labels = unique_labels(backends);
  // An unknown id fails in make_env (std::invalid_argument naming it: exit 1) before any output.
  const std::vector<std::string> ids = o.task == "all" ? tasks::task_ids() : std::vector<std::string>{o.task};

  std::vector<TaskResult> results;
  for (const std::string& id : ids) results.push_back(compare_task(id, backends, labels, o));

  const nlohmann::ordered_json j = to_json(results, backends, o);
  std::vector<fs::path> csvs;
  fs::path dir;
  if (!o.out_dir.empty()) {
    dir = o.out_dir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw std::runtime_error("cannot create output folder '" + dir.string() + "'" + (ec ? ": " + ec.message() : ""));
    io::atomic_write(dir / "compare.json", j.dump(2) + "\n");
    io::atomic_write(dir / "compare.md", markdown(results, o, backends));
    for (const TaskResult& t : results) {
      csvs.push_back(dir / ("divergence_" + file_safe(t.task) + ".csv"));
      io::atomic_write(csvs.back(), divergence_csv(t));
    }
  }

  if (o.json) {
    out << j.dump(2) << '\n';
  } else {
    print_text(out, results, o, backends);
  }
  out.flush();

  if (!o.out_dir.empty()) {
    std::vector<std::string> inputs;
    for (const auto& c : csvs) inputs.push_back(c.string());
    try {
      run_plot_script("plot_divergence.py", dir / "divergence.png", inputs);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + " (the other files in '" + dir.string() + "' were written)");
    }
    err << "goalbench: wrote compare.md, compare.json, " << csvs.size() << " divergence CSV"
        << (csvs.size() == 1 ? "" : "s") << " and divergence.png in '" << dir.string() << "'\n";
  }
  return 0;
}

}  // namespace goalbench::cli
