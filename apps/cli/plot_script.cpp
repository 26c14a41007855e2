// Plots are drawn by matplotlib scripts in scripts/, run as a child process; this runs one.
#include "commands.hpp"

#include "goalbench/io/atomic_file.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

extern char** environ;

namespace goalbench::cli {
namespace fs = std::filesystem;
namespace {

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
    if (b != std::string::npos) last = line.substr(b, e - b + 1);
  }
  return last;
}

// Runs PYTHON scripts/<script_name> ARGS... with its output in LOG; returns what it printed.
// Throws std::runtime_error "<what> failed: 'COMMAND' why" if it cannot run or fails.
std::string run_python_script(const std::string& what, const std::string& script_name, const std::vector<std::string>& arguments,
                              const fs::path& log) {
  const char* python_env = std::getenv("GOALBENCH_PYTHON");
  const std::string python = python_env && *python_env ? python_env : "/usr/bin/python3";
  const fs::path script = fs::path(GOALBENCH_SCRIPTS_DIR) / script_name;
  std::vector<std::string> args{python, script.string()};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::string command;
  for (const auto& a : args) {
    if (!command.empty()) command += ' ';
    command += shell_quote(a);
  }
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(log, ec);
    throw std::runtime_error(what + " failed: '" + command + "' " + why);
  };
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) fail("cannot run: no script '" + script.string() + "'");

  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) fail(std::string("cannot run: ") + std::strerror(spawned));

  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) fail(std::string("cannot wait for it: ") + std::strerror(errno));
  }
  const std::string printed = last_line(log);
  std::string detail;
  if (!printed.empty()) detail.append(": ").append(printed);
  if (WIFSIGNALED(status)) fail("was killed by signal " + std::to_string(WTERMSIG(status)) + detail);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    fail(code == 127 && printed.empty() ? "cannot run: exit status 127 (no such program?)"
                                        : "exited with status " + std::to_string(code) + detail);
  }
  std::string text = read_text(log);
  fs::remove(log, ec);
  return text;
}

}  // namespace

std::string run_plot_script(const std::string& script_name, const fs::path& output, const std::vector<std::string>& inputs,
                            const std::vector<std::string>& options) {
  // The temporary keeps the extension: matplotlib picks the format from it.
  io::AtomicFile image(output, io::TemporaryName::kKeepsExtension);
  std::vector<std::string> args{"--out", image.temporary().string()};
  args.insert(args.end(), options.begin(), options.end());
  args.insert(args.end(), inputs.begin(), inputs.end());
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(output, ignored);  // a plot of earlier data would not match the new files
    throw std::runtime_error(why);
  };
  std::string text;
  try {
    text = run_python_script("plot", script_name, args, output.string() + ".log");
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  std::error_code ec;
  const auto size = fs::file_size(image.temporary(), ec);  // the temporary exists from the start: empty is nothing written
  if (ec || size == 0) fail("plot failed: " + script_name + " wrote no image");
  try {
    image.commit();
  } catch (const std::runtime_error& e) {
    fail(std::string("plot failed: it ran, but ") + e.what());
  }
  return text;
}

std::string run_report_script(const fs::path& out_dir, const std::vector<std::string>& inputs,
                              const std::vector<std::string>& options) {
  // Written into a temporary folder beside OUT, which then replaces OUT whole: a failed or killed
  // report leaves the previous one as it was.
  const fs::path dir = fs::absolute(out_dir).lexically_normal();
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  const fs::path tmp = dir.string() + suffix, old = dir.string() + ".old" + suffix;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  std::vector<std::string> args{"--out", tmp.string()};
  args.insert(args.end(), options.begin(), options.end());
  args.insert(args.end(), inputs.begin(), inputs.end());
  std::string text;
  try {
    text = run_python_script("report", "report.py", args, tmp.string() + ".log");
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  if (fs::exists(dir)) fs::rename(dir, old);
  fs::rename(tmp, dir);
  fs::remove_all(old, ec);
  return text;
}

}  // namespace goalbench::cli
