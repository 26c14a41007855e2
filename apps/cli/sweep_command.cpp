// goalbench sweep run | status | cell: a sweep directory brought up to date by a local pool of
// processes or by a Slurm array job; its state read back from the cells' records and Slurm.
#include "commands.hpp"
#include "sweep.hpp"

#include "goalbench/io/atomic_file.hpp"
#include "goalbench/io/file_lock.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

extern char** environ;

namespace goalbench::cli {
namespace fs = std::filesystem;
namespace {

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted = true; }

// The goalbench executable the cells run in: $GOALBENCH_EXE (tests set it), else this process's.
std::string goalbench_exe() {
  if (const char* e = std::getenv("GOALBENCH_EXE"); e && *e) return e;
  return fs::read_symlink("/proc/self/exe").string();
}

// Every param but the budget: what makes a cell the same run.
nlohmann::json identity(nlohmann::json params) {
  params.erase("steps");
  return params;
}

// How a cell stands: its record, corrected by its lock (a record left "running" by a killed
// process is interrupted: pending) and by its run directory's metrics (done at fewer steps than now
// asked, or with the directory removed to run it again: pending).
CellRecord current(const fs::path& dir, const SweepCell& cell, std::int64_t total_steps) {
  const std::optional<CellRecord> record = read_cell_record(dir, cell.name);
  CellRecord r = record.value_or(new_cell_record(cell.name, cell.params));
  r.env_steps = metrics_env_steps(cell_dir(dir, cell.name));
  // Without a record (a clone of committed results: config.json and metrics.csv only), a cell
  // whose metrics reach its budget is done.
  if (!record && total_steps > 0 && r.env_steps >= total_steps) r.state = CellState::Done;
  if (r.state == CellState::Running && !io::is_locked(cell_lock_path(dir, cell.name))) r.state = CellState::Pending;
  if (r.state == CellState::Done && r.env_steps < total_steps) r.state = CellState::Pending;
  r.total_steps = total_steps;
  return r;
}

void write_sweep_json(const fs::path& dir, const Sweep& sweep, const std::vector<CellRecord>& records) {
  nlohmann::json cells = nlohmann::json::array();
  for (std::size_t i = 0; i < sweep.cells.size(); ++i) {
    const SweepCell& c = sweep.cells[i];
    const CellRecord& r = records[i];
    cells.push_back({{"name", c.name},
                     {"params", c.params},
                     {"declared", c.declared},
                     {"state", name_of(r.state)},
                     {"attempts", r.attempts},
                     {"env_steps", r.env_steps},
                     {"total_steps", r.total_steps},
                     {"message", r.message}});
  }
  const nlohmann::json j = {{"sweep", sweep.name},
                            {"file", sweep.file},  // as given: results committed from a clone name it the same way
                            {"scale", sweep.scale},
                            {"cells", cells}};
  io::atomic_write(dir / "sweep.json", j.dump(2) + "\n");
}

// The sweep as its file now says, checked against what the directory already holds: a cell that
// exists with other options than the file now gives it is refused (a raised budget is allowed).
// `selected`: the cells this run is to bring up to date (--only), in the file's order.
Sweep prepare(const SweepRunOptions& o, std::vector<CellRecord>& records, std::vector<std::size_t>& selected) {
  Sweep sweep = read_sweep(o.file, o.scale);
  selected.clear();
  for (std::size_t i = 0; i < sweep.cells.size(); ++i)
    if (o.only.empty() || cell_matches(sweep.cells[i], o.only)) selected.push_back(i);
  if (selected.empty()) throw UsageError("--only '" + o.only + "' matches none of the sweep's cells");
  const fs::path dir(o.out_dir);
  if (fs::exists(dir / "sweep.json")) {
    const nlohmann::json old = read_json_file(dir / "sweep.json");
    if (old.value("sweep", "") != sweep.name)
      throw std::runtime_error("'" + o.out_dir + "' holds the sweep '" + old.value("sweep", "") + "', not '" +
                               sweep.name + "'; choose another --out");
  }
  records.clear();
  for (const SweepCell& c : sweep.cells) {
    if (const auto r = read_cell_record(dir, c.name); r && identity(r->params) != identity(c.params))
      throw std::runtime_error("the cell " + c.name + " in '" + o.out_dir + "' was run with other options (" +
                               identity(r->params).dump() + ") than " + o.file + " now gives it (" +
                               identity(c.params).dump() + "); use another --out or restore the file");
    records.push_back(current(dir, c, cell_options(c.params).steps));
  }
  fs::create_directories(dir);
  // sweep.json lists every cell of the file, run or not (a report names the missing ones).
  write_sweep_json(dir, sweep, records);
  return sweep;
}

int threads_of(const learner::TrainOptions& o) { return std::max(o.envs, o.sac.parallel_update ? 2 : 1); }

// A child `goalbench sweep cell DIR --cell NAME`, its output appended to the cell's log.txt.
pid_t spawn_cell(const fs::path& dir, const std::string& cell) {
  const fs::path log = cell_dir(dir, cell) / "log.txt";
  fs::create_directories(log.parent_path());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const std::string exe = goalbench_exe(), d = dir.string();
  std::vector<std::string> args = {exe, "sweep", "cell", d, "--cell", cell};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
  return pid;
}

struct Counts {
  int done = 0, running = 0, failed = 0, pending = 0;
};
Counts count(const std::vector<CellRecord>& records) {
  Counts c;
  for (const CellRecord& r : records) {
    switch (r.state) {
      case CellState::Done: ++c.done; break;
      case CellState::Running: ++c.running; break;
      case CellState::Failed: ++c.failed; break;
      case CellState::Pending: ++c.pending; break;
    }
  }
  return c;
}

int run_local(const SweepRunOptions& o, const Sweep& sweep, std::vector<CellRecord>& records,
              const std::vector<std::size_t>& selected, std::ostream& out, std::ostream& err) {
  const fs::path dir(o.out_dir);
  int widest = 1;
  std::vector<std::size_t> queue;
  for (std::size_t i : selected)
    if (records[i].state != CellState::Done) {
      queue.push_back(i);
      widest = std::max(widest, threads_of(cell_options(sweep.cells[i].params)));
    }
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int jobs = o.jobs ? *o.jobs : std::max(1, cores / widest);
  std::reverse(queue.begin(), queue.end());  // popped from the back: the file's order
  std::map<std::size_t, int> tries;
  std::map<pid_t, std::size_t> running;

  struct sigaction action {}, previous_int{}, previous_term{};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  interrupted = false;
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);

  std::int64_t total = 0, at_start = 0;
  for (std::size_t i : selected) {
    total += records[i].total_steps;
    at_start += std::min(records[i].env_steps, records[i].total_steps);
  }
  const auto started = std::chrono::steady_clock::now();
  double last_print = -1;
  // A line every few seconds on a terminal; in a log, one a minute and one per finished cell.
  const bool terminal = &err == &std::cerr && ::isatty(STDERR_FILENO);
  const double every = terminal ? 2.0 : 60.0;
  auto progress = [&](bool force) {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!force && now - last_print < every) return;
    last_print = now;
    std::int64_t steps = 0;
    for (std::size_t i : selected)
      steps += std::min(records[i].total_steps, records[i].state == CellState::Done
                                                    ? records[i].total_steps
                                                    : metrics_env_steps(cell_dir(dir, sweep.cells[i].name)));
    const double rate = now > 0 ? static_cast<double>(steps - at_start) / now : 0.0;
    std::vector<CellRecord> these;
    for (std::size_t i : selected) these.push_back(records[i]);
    const Counts c = count(these);
    err << "sweep " << sweep.name << ": " << c.done << " done, " << c.running << " running, " << c.failed
        << " failed, " << c.pending << " pending  " << std::fixed << std::setprecision(0) << rate
        << " steps/s  left " << learner::format_duration(rate > 0 ? static_cast<double>(total - steps) / rate : NAN)
        << std::defaultfloat << '\n';
  };

  err << "sweep " << sweep.name << ": " << queue.size() << " of " << selected.size() << " cells to run, " << jobs
      << " at a time, in " << o.out_dir << '\n';
  while (!queue.empty() || !running.empty()) {
    while (!interrupted && !queue.empty() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = queue.back();
      queue.pop_back();
      running.emplace(spawn_cell(dir, sweep.cells[i].name), i);
      records[i].state = CellState::Running;
      ++tries[i];
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      progress(false);
      // A finished cell is noticed within 20 ms: next to a cell of seconds that is ~1%, of minutes nothing.
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    records[i] = current(dir, sweep.cells[i], records[i].total_steps);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && records[i].state == CellState::Done;
    if (!ok && !interrupted) {
      records[i].state = CellState::Failed;
      if (tries[i] <= o.retries) {
        err << "sweep " << sweep.name << ": " << sweep.cells[i].name << " failed (see its log.txt); retrying\n";
        queue.push_back(i);
      } else {
        err << "sweep " << sweep.name << ": " << sweep.cells[i].name << " failed " << tries[i]
            << " times; see " << (cell_dir(dir, sweep.cells[i].name) / "log.txt").string() << '\n';
      }
    }
    write_sweep_json(dir, sweep, records);
    progress(true);
  }
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  for (std::size_t i = 0; i < records.size(); ++i) records[i] = current(dir, sweep.cells[i], records[i].total_steps);
  write_sweep_json(dir, sweep, records);
  std::vector<CellRecord> ran;
  for (std::size_t i : selected) ran.push_back(records[i]);
  const Counts c = count(ran);
  out << "sweep " << sweep.name << ": " << c.done << " done, " << c.failed << " failed, " << c.pending + c.running
      << " pending" << (selected.size() < records.size() ? " (of the cells --only selects)" : "") << ", in "
      << o.out_dir << '\n';
  if (interrupted) {
    err << "goalbench: interrupted; the same command resumes the sweep\n";
    return 130;
  }
  return c.failed > 0 || c.pending > 0 ? 1 : 0;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Runs a command, returning its exit code and what it printed on stdout.
std::pair<int, std::string> capture(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run '" + command + "'");
  std::string text;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 1, text};
}

std::map<std::string, std::string> slurm_states(const fs::path& dir);

// Whether Slurm still holds a task in this state to run (or running): not one it has finished with.
bool slurm_queued(const std::string& state) {
  static const std::set<std::string> finished = {"BOOT_FAIL", "CANCELLED", "COMPLETED", "DEADLINE",     "FAILED",
                                                 "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "TIMEOUT"};
  return !finished.contains(state);
}

int run_slurm(const SweepRunOptions& o, const Sweep& sweep, std::vector<CellRecord>& records,
              const std::vector<std::size_t>& selected, std::ostream& out, std::ostream& err) {
  const fs::path dir = fs::absolute(o.out_dir);
  std::vector<std::string> cells;
  int widest = 1, busy = 0;
  const auto queued = slurm_states(dir);
  for (std::size_t i : selected) {
    if (records[i].state == CellState::Done) continue;
    // A cell running (its lock held) or still queued in Slurm is skipped, not refused: so the same
    // command resubmits the interrupted cells while others of the sweep run or wait.
    if (const auto q = queued.find(records[i].name);
        records[i].state == CellState::Running || (q != queued.end() && slurm_queued(q->second))) {
      ++busy;
      continue;
    }
    cells.push_back(sweep.cells[i].name);
    widest = std::max(widest, threads_of(cell_options(sweep.cells[i].params)));
    fs::create_directories(cell_dir(dir, sweep.cells[i].name));
  }
  if (busy > 0)
    err << "sweep " << sweep.name << ": " << busy << " cells running or queued in Slurm are not submitted again\n";
  if (cells.empty()) {
    out << "sweep " << sweep.name << ": " << (busy > 0 ? "every cell is done, running or queued" : "every cell is done")
        << ", nothing to submit\n";
    return 0;
  }
  const fs::path slurm = dir / ".sweep" / "slurm";
  fs::create_directories(slurm / "logs");
  int n = 0;
  while (fs::exists(slurm / ("array-" + std::to_string(n) + ".txt"))) ++n;
  const fs::path list = slurm / ("array-" + std::to_string(n) + ".txt"),
                 script = slurm / ("array-" + std::to_string(n) + ".sbatch");
  std::string names;
  for (const std::string& c : cells) names += c + "\n";
  io::atomic_write(list, names);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# goalbench sweep " << sweep.name << ": one array task per cell of " << list.filename().string()
    << "; a requeued or resubmitted task resumes its cell from its checkpoint.\n"
    << "#SBATCH --job-name=goalbench-" << sweep.name << '\n'
    << "#SBATCH --array=0-" << cells.size() - 1 << (o.throttle ? "%" + std::to_string(*o.throttle) : "") << '\n'
    << "#SBATCH --cpus-per-task=" << (o.cpus ? *o.cpus : widest) << '\n'
    << "#SBATCH --output=" << (slurm / "logs" / "%A_%a.out").string() << '\n'
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --requeue\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << '\n';
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << '\n';
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << '\n';
  s << "set -euo pipefail\n"
    << "cell=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quote(list.string()) << ")\n"
    << "exec " << shell_quote(goalbench_exe()) << " sweep cell " << shell_quote(dir.string())
    << " --cell \"$cell\" >> " << shell_quote(dir.string()) << "/\"$cell\"/log.txt 2>&1\n";
  io::atomic_write(script, s.str());
  fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
  const auto [rc, printed] = capture("sbatch --parsable " + shell_quote(script.string()) + " 2>&1");
  if (rc != 0) throw std::runtime_error("sbatch " + script.string() + " failed: " + printed);
  const std::string job = printed.substr(0, printed.find_first_of(";\n"));
  nlohmann::json jobs = fs::exists(slurm / "jobs.json") ? read_json_file(slurm / "jobs.json") : nlohmann::json::array();
  jobs.push_back({{"job", job}, {"script", script.string()}, {"cells", cells}});
  io::atomic_write(slurm / "jobs.json", jobs.dump(2) + "\n");
  out << "sweep " << sweep.name << ": submitted array job " << job << " (" << cells.size() << " cells) from "
      << script.string() << "; 'goalbench sweep status " << o.out_dir << "' follows it\n";
  return 0;
}

// Slurm's view of the sweep's jobs: cell -> its latest array task's state (PENDING, RUNNING,
// CANCELLED ...), from squeue.
std::map<std::string, std::string> slurm_states(const fs::path& dir) {
  std::map<std::string, std::string> states;
  const fs::path jobs_file = dir / ".sweep" / "slurm" / "jobs.json";
  if (!fs::exists(jobs_file)) return states;
  for (const auto& job : read_json_file(jobs_file)) {
    const std::string id = job.at("job").get<std::string>();
    const auto cells = job.at("cells").get<std::vector<std::string>>();
    // -t all: a finished task's state too (CANCELLED, TIMEOUT ...: why its cell is pending) while
    // slurmctld keeps it (MinJobAge); a later job's state of a resubmitted cell overrides it.
    const auto [rc, text] = capture("squeue -h -r -t all -j " + shell_quote(id) + " -o '%i %T' 2>/dev/null");
    if (rc != 0) continue;
    std::istringstream lines(text);
    std::string task, state;
    while (lines >> task >> state) {
      const auto us = task.find('_');
      if (us == std::string::npos) continue;
      try {
        const std::size_t index = std::stoul(task.substr(us + 1));
        if (index < cells.size()) states[cells[index]] = state;
      } catch (const std::exception&) {
      }
    }
  }
  return states;
}

}  // namespace

int run_sweep(const SweepRunOptions& o, std::ostream& out, std::ostream& err) {
  if (o.executor != "local" && o.executor != "slurm")
    throw UsageError("--executor '" + o.executor + "' is not one of local, slurm");
  std::vector<CellRecord> records;
  std::vector<std::size_t> selected;
  const Sweep sweep = prepare(o, records, selected);
  return o.executor == "slurm" ? run_slurm(o, sweep, records, selected, out, err)
                               : run_local(o, sweep, records, selected, out, err);
}

int run_sweep_status(const SweepStatusOptions& o, std::ostream& out, std::ostream&) {
  const fs::path dir(o.dir);
  if (!fs::exists(dir / "sweep.json")) throw std::runtime_error("'" + o.dir + "' is not a sweep directory (no sweep.json)");
  const nlohmann::json j = read_json_file(dir / "sweep.json");
  Sweep sweep;
  sweep.name = j.value("sweep", "");
  sweep.file = j.value("file", "");
  sweep.scale = j.value("scale", 1.0);
  std::vector<CellRecord> records;
  for (const auto& c : j.at("cells")) {
    sweep.cells.push_back({c.at("name").get<std::string>(), c.at("params"), c.value("declared", "")});
    records.push_back(current(dir, sweep.cells.back(), c.value("total_steps", std::int64_t{0})));
  }
  const auto slurm = slurm_states(dir);
  std::vector<std::vector<std::string>> rows = {{"cell", "state", "steps", "attempts", "success", "slurm"}};
  for (std::size_t i = 0; i < records.size(); ++i) {
    const CellRecord& r = records[i];
    const std::vector<std::string> last = last_metrics_row(cell_dir(dir, r.name));
    const std::string success = last.size() > 3 ? last[3] : "-";  // success_rate
    const auto s = slurm.find(r.name);
    rows.push_back({r.name, name_of(r.state), std::to_string(r.env_steps) + "/" + std::to_string(r.total_steps),
                    std::to_string(r.attempts), success, s == slurm.end() ? "-" : s->second});
  }
  print_aligned(out, rows);
  const Counts c = count(records);
  out << "sweep " << sweep.name << ": " << c.done << " done, " << c.running << " running, " << c.failed << " failed, "
      << c.pending << " pending (" << records.size() << " cells)\n";
  write_sweep_json(dir, sweep, records);
  return 0;
}

int run_sweep_cell_command(const SweepCellOptions& o, std::ostream& out, std::ostream&) {
  return run_sweep_cell(o.dir, o.cell, out);
}

}  // namespace goalbench::cli
