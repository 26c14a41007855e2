// goalbench compare, run in-process through run_cli.
#include "run_cli.hpp"
#include "goalbench/cli/cli.hpp"
#include "goalbench/physics/world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using goalbench::cli::testing::Result;
using goalbench::cli::testing::run;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

using goalbench::cli::testing::TempDir;
using goalbench::cli::testing::holds_a_temporary;

bool has_backend(const std::string& name) {
  const auto names = goalbench::physics::backend_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<std::string> kReachTwice = {"compare", "--task", "FetchReach-v1", "--backends", "bullet,bullet",
                                              "--episodes", "2"};

std::vector<std::string> with(std::vector<std::string> args, std::initializer_list<std::string> more) {
  args.insert(args.end(), more);
  return args;
}

TEST(Compare, SameBackendTwiceIsBitExact) {
  const Result r = run(with(kReachTwice, {"--json"}));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("tasks").size(), 1u);
  const auto& task = j["tasks"][0];
  EXPECT_EQ(task.at("task"), "FetchReach-v1");
  ASSERT_EQ(task.at("backends").size(), 2u);
  for (const auto& b : task["backends"]) {
    EXPECT_EQ(b.at("backend"), "bullet");
    EXPECT_GT(b.at("env_steps_per_s").get<double>(), 0.0);
    EXPECT_EQ(b.at("success_rate").get<double>(), 1.0);  // the scripted Reach expert
    EXPECT_GE(b.at("contacts_per_step").get<double>(), 0.0);
    const auto& d = b.at("divergence");
    EXPECT_EQ(d.at("max").get<double>(), 0.0);
    EXPECT_EQ(d.at("mean").get<double>(), 0.0);
    EXPECT_EQ(b.at("initial_difference").get<double>(), 0.0);
    ASSERT_EQ(d.at("per_step_mean").size(), 51u);  // t = 0 (reset) .. 50
    ASSERT_EQ(d.at("per_step_max").size(), 51u);
    for (const auto& v : d["per_step_max"]) EXPECT_EQ(v.get<double>(), 0.0);
  }
  EXPECT_TRUE(task["backends"][0].at("reference").get<bool>());
  EXPECT_FALSE(task["backends"][1].at("reference").get<bool>());
  // Same backend, same seeds, same policy: the closed-loop runs agree too.
  EXPECT_EQ(task["backends"][0]["contacts_per_step"], task["backends"][1]["contacts_per_step"]);
}

TEST(Compare, TextTableHasARowPerBackend) {
  const Result r = run(kReachTwice);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  const auto header = std::find_if(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("backend ", 0) == 0; });
  ASSERT_NE(header, lines.end()) << r.out;
  for (const char* column : {"steps/s", "success", "contacts/step", "div mean", "div max", "initial diff"})
    EXPECT_NE(header->find(column), std::string::npos) << column;
  ASSERT_GE(lines.end() - header, 3) << r.out;
  EXPECT_EQ(header[1].rfind("bullet_1 (ref) ", 0), 0u) << header[1];
  EXPECT_EQ(header[2].rfind("bullet_2 ", 0), 0u) << header[2];
  EXPECT_NE(header[1].find(" 1.00 "), std::string::npos) << header[1];
  EXPECT_NE(std::find(lines.begin(), lines.end(), "FetchReach-v1"), lines.end()) << r.out;
}

TEST(Compare, OutWritesTheReportTheCsvAndThePlot) {
  const TempDir dir("goalbench_compare", false);
  const fs::path out = dir / "report";  // created by the command
  const Result r = run(with(kReachTwice, {"--json", "--out", out.string()}));
  ASSERT_EQ(r.code, 0) << r.err;

  for (const char* name : {"compare.md", "compare.json", "divergence_FetchReach-v1.csv", "divergence.png"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    EXPECT_EQ(name.find(".log"), std::string::npos) << name;
  }

  EXPECT_EQ(nlohmann::json::parse(read_file(out / "compare.json")), nlohmann::json::parse(r.out));

  const std::string md = read_file(out / "compare.md");
  EXPECT_NE(md.find("## FetchReach-v1"), std::string::npos) << md;
  EXPECT_NE(md.find("| backend | steps/s | success | contacts/step | div mean | div max | initial diff |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| bullet_2 |"), std::string::npos) << md;

  const auto csv = lines_of(read_file(out / "divergence_FetchReach-v1.csv"));
  ASSERT_EQ(csv.size(), 1u + 51u);
  EXPECT_EQ(csv[0], "t,bullet_1_mean,bullet_1_max,bullet_2_mean,bullet_2_max");
  EXPECT_EQ(csv[1], "0,0,0,0,0");
  EXPECT_EQ(csv[51], "50,0,0,0,0");

  const std::string png = read_file(out / "divergence.png");
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(Compare, AFailedPlotNamesTheCommandAndKeepsTheOtherFiles) {
  const TempDir dir("goalbench_compare", false);
  ASSERT_EQ(setenv("GOALBENCH_PYTHON", "/bin/false", 1), 0);
  const Result r = run({"compare", "--task", "FetchReach-v1", "--backends", "bullet,bullet", "--episodes", "1", "--out",
                        dir.path().string()});
  unsetenv("GOALBENCH_PYTHON");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("goalbench: error: plot failed: '/bin/false ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("plot_divergence.py"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(r.out.empty());  // the table was printed before the plot
  for (const char* name : {"compare.md", "compare.json", "divergence_FetchReach-v1.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
  EXPECT_FALSE(fs::exists(dir / "divergence.png"));
  EXPECT_FALSE(holds_a_temporary(dir.path()));
}

TEST(Compare, ASingleBackendIsAUsageError) {
  const Result r = run({"compare", "--task", "FetchReach-v1", "--backends", "bullet", "--episodes", "1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("goalbench: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("at least two backends"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Compare, AnUnknownBackendIsNamedWithTheKnownOnes) {
  const Result r = run({"compare", "--task", "FetchReach-v1", "--backends", "bullet,havok", "--episodes", "1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("goalbench: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("'havok'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("known: bullet"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const Result empty = run({"compare", "--task", "FetchReach-v1", "--backends", "bullet,,bullet"});
  EXPECT_EQ(empty.code, 2) << empty.err;
}

TEST(Compare, AnUnknownTaskIsARuntimeErrorNamingIt) {
  const Result r = run({"compare", "--task", "FetchNope-v9", "--backends", "bullet,bullet", "--episodes", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("goalbench: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("FetchNope-v9"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("FetchReach-v1"), std::string::npos) << r.err;  // the registry lists the known ids
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Compare, TaskIsRequired) {
  const Result r = run({"compare", "--backends", "bullet,bullet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--task"), std::string::npos) << r.err;
}

TEST(Compare, BulletAndMujocoStartFromTheSameReachState) {
  if (!has_backend("mujoco")) GTEST_SKIP() << "no mujoco backend in this build";
  const Result r = run({"compare", "--task", "FetchReach-v1", "--backends", "bullet,mujoco", "--episodes", "2", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& backends = j.at("tasks").at(0).at("backends");
  ASSERT_EQ(backends.size(), 2u);
  EXPECT_EQ(backends[0].at("backend"), "bullet");
  EXPECT_EQ(backends[0].at("divergence").at("max").get<double>(), 0.0);  // its own replay
  EXPECT_EQ(backends[1].at("backend"), "mujoco");
  EXPECT_LT(backends[1].at("initial_difference").get<double>(), 0.005);
  EXPECT_GE(backends[1].at("divergence").at("max").get<double>(), backends[1].at("divergence").at("mean").get<double>());
}

// The object tasks also compare the objects' poses, position in metres and orientation in
// radians apart: zero for a backend against itself, and for the block in the hand, where the 7-D
// goal mixes the two, separate and within their ranges against another engine.
TEST(Compare, ObjectTasksCompareTheObjectsPoseInMetresAndRadians) {
  const Result self = run({"compare", "--task", "FetchPush-v1", "--backends", "bullet,bullet", "--episodes", "1", "--json"});
  ASSERT_EQ(self.code, 0) << self.err;
  const auto same = nlohmann::json::parse(self.out);
  for (const auto& b : same.at("tasks").at(0).at("backends")) {
    const auto& o = b.at("object_divergence");
    EXPECT_EQ(o.at("position").at("max").get<double>(), 0.0);
    EXPECT_EQ(o.at("rotation").at("max").get<double>(), 0.0);
    EXPECT_EQ(o.at("position").at("per_step_mean").size(), 51u);
  }
  const Result reach = run(with(kReachTwice, {"--json"}));
  ASSERT_EQ(reach.code, 0) << reach.err;
  EXPECT_FALSE(nlohmann::json::parse(reach.out)["tasks"][0]["backends"][1].contains("object_divergence"));

  if (!has_backend("mujoco")) GTEST_SKIP() << "no mujoco backend in this build";
  const Result hand = run({"compare", "--task", "HandManipulateBlock-v0", "--backends", "bullet,mujoco", "--episodes", "1",
                           "--policy", "zero", "--json"});
  ASSERT_EQ(hand.code, 0) << hand.err;
  const auto j = nlohmann::json::parse(hand.out);
  const auto& o = j.at("tasks").at(0).at("backends").at(1).at("object_divergence");
  const double position = o.at("position").at("mean").get<double>(), rotation = o.at("rotation").at("mean").get<double>();
  EXPECT_GT(position, 0.0);
  EXPECT_LT(position, 0.1);  // the block stays in the palm on both engines
  EXPECT_GT(rotation, 0.0);
  EXPECT_LE(o.at("rotation").at("max").get<double>(), M_PI);
}

}  // namespace
