// The VDS mazes: layouts, the wall rule against the reference's grid rule, the goal distribution,
// and the scripted expert against the reachable fraction.
#include "../../tasks/maze/maze.hpp"
#include "goalbench/tasks/registry.hpp"
#include "expert_rate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace goalbench::tasks::maze {
namespace {

using Eigen::Vector2d;

const std::vector<std::string> kMazes = {"MazeA-v0", "MazeB-v0", "MazeC-v0"};

// The reference's step (zzyunzhi/vds maze.py), written from tasks.md §6.2 with the grid lookup.
Vector2d reference_step(const MazeLayout& layout, Vector2d x, const Vector2d& action) {
  const Vector2d a = action.cwiseMax(-1.0).cwiseMin(1.0);
  for (int k = 0; k < 10; ++k) {
    const Vector2d next = x + a * 0.01;
    const auto [r, c] = MazeLayout::cell_of(next);
    if (layout.is_wall(r, c)) break;
    x = next;
  }
  return x;
}

std::unique_ptr<MazeEnv> make_maze(const std::string& id, const std::string& backend = "bullet") {
  EnvOptions options;
  options.backend = backend;
  auto env = make_env(id, options);
  auto* maze = dynamic_cast<MazeEnv*>(env.get());
  EXPECT_NE(maze, nullptr);
  env.release();
  return std::unique_ptr<MazeEnv>(maze);
}

class Mazes : public ::testing::TestWithParam<std::string> {};

TEST_P(Mazes, LayoutsHaveTheReferenceCounts) {
  const MazeLayout& m = *find_maze(GetParam());
  const std::map<std::string, std::array<std::size_t, 2>> counts = {
      {"MazeA-v0", {100, 100}}, {"MazeB-v0", {99, 99}}, {"MazeC-v0", {97, 72}}};
  EXPECT_EQ(m.free_cells().size(), counts.at(GetParam())[0]);
  EXPECT_EQ(m.reachable_cells().size(), counts.at(GetParam())[1]);
  for (int i = 0; i < kGrid; ++i) {  // the border is wall all round
    EXPECT_TRUE(m.is_wall(0, i) && m.is_wall(12, i) && m.is_wall(i, 0) && m.is_wall(i, 12));
  }
}

TEST_P(Mazes, StartsAtTheCentreOfTheStartCell) {
  auto env = make_maze(GetParam());
  const std::map<std::string, Vector2d> starts = {{"MazeA-v0", {-0.769230769, -0.769230769}},
                                                  {"MazeB-v0", {-0.769230769, 0.769230769}},
                                                  {"MazeC-v0", {0.769230769, -0.769230769}}};
  const Observation o = env->reset(0);
  EXPECT_NEAR((o.observation - starts.at(GetParam())).norm(), 0.0, 1e-8);
  EXPECT_EQ(o.achieved_goal, o.observation);
  EXPECT_EQ(env->reset(5).observation, o.observation);  // the same start every episode
}

// The Bullet query decides exactly as the grid does: on a fine lattice of points over the whole
// square and around it, and for points a hair either side of every cell face.
TEST_P(Mazes, WallQueriesAgreeWithTheGridEverywhere) {
  auto env = make_maze(GetParam());
  const MazeLayout& m = env->layout();
  auto grid_free = [&](const Vector2d& x) {
    const auto [r, c] = MazeLayout::cell_of(x);
    return !m.is_wall(r, c);
  };
  int checked = 0;
  for (int i = 0; i <= 600; ++i)
    for (int j = 0; j <= 600; ++j) {
      const Vector2d x(-1.2 + 2.4 * (i + 0.37) / 600, -1.2 + 2.4 * (j + 0.61) / 600);
      ASSERT_EQ(env->is_free(x), grid_free(x)) << x.transpose();
      ++checked;
    }
  for (int k = 1; k < kGrid; ++k) {
    const double face = k * kCell - 1.0;
    for (int c = 0; c < kGrid; ++c) {
      const double along = (c + 0.5) * kCell - 1.0;
      for (double side : {-1e-9, 1e-9}) {
        ASSERT_EQ(env->is_free({face + side, along}), grid_free({face + side, along})) << k << " " << c;
        ASSERT_EQ(env->is_free({along, face + side}), grid_free({along, face + side})) << k << " " << c;
      }
    }
  }
  EXPECT_GT(checked, 360000);
}

// From the centre of every free cell, towards each of its eight neighbours (and beyond, into
// walls), at several speeds: the env's trajectory equals the reference rule's, bit for bit.
TEST_P(Mazes, EveryFreeCellsNeighboursAreWalkedLikeTheReference) {
  auto env = make_maze(GetParam());
  const MazeLayout& m = env->layout();
  int moves = 0, stopped = 0;
  for (const auto& [r, c] : m.free_cells()) {
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        for (double speed : {0.3, 0.77, 1.0, 1.6}) {
          env->reset(0);
          // Teleport to the cell centre through the task state (as a restore would).
          EnvState s = env->save_state();
          Vector2d x = MazeLayout::cell_centre(r, c);
          s.task = {x.x(), x.y()};
          env->restore_state(s);
          Vector a(2);
          a << dr * speed, dc * speed * 0.93;
          for (int t = 0; t < 5; ++t) {
            const Vector2d expected = reference_step(m, x, a);
            const Vector2d got = env->step(a).observation.observation;
            ASSERT_EQ(got, expected) << "cell " << r << "," << c << " dir " << dr << "," << dc << " t " << t;
            const Vector2d full = Vector2d(a).cwiseMax(-1.0).cwiseMin(1.0) * 0.1;
            stopped += (expected - x).norm() < 0.999 * full.norm();
            x = expected;
            ++moves;
          }
        }
      }
  }
  EXPECT_GT(stopped, 1000);  // many moves end at a wall: the rule is exercised
  EXPECT_GT(moves, 10000);
}

// Random walks: long trajectories along walls, compared with the reference rule bit for bit.
TEST_P(Mazes, RandomWalksFollowTheReferenceRule) {
  auto env = make_maze(GetParam());
  Rng rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int episode = 0; episode < 200; ++episode) {
    Vector2d x = env->reset(episode).observation;
    for (int t = 0; t < 50; ++t) {
      Vector a(2);
      a << u(rng), u(rng);
      const Vector2d expected = reference_step(env->layout(), x, a);
      ASSERT_EQ(env->step(a).observation.observation, expected) << episode << " " << t;
      x = expected;
    }
  }
}

TEST_P(Mazes, GoalsAreUniformOverFreeCells) {
  auto env = make_maze(GetParam());
  const MazeLayout& m = env->layout();
  std::map<std::array<int, 2>, int> hits;
  Rng rng(5);
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    const Vector g = env->sample_goal(rng);
    ASSERT_TRUE(env->is_free(g)) << g.transpose();
    ++hits[MazeLayout::cell_of(g)];
  }
  const auto free = m.free_cells();
  EXPECT_EQ(hits.size(), free.size());  // every free cell, the start's included, and no wall
  const double expected = static_cast<double>(n) / free.size();
  for (const auto& [cell, count] : hits) EXPECT_NEAR(count, expected, 5 * std::sqrt(expected)) << cell[0] << "," << cell[1];
}

TEST_P(Mazes, SameTrajectoryOnEveryBackend) {
  std::vector<std::vector<Vector>> runs;
  for (const std::string& backend : physics::backend_names()) {
    auto env = make_maze(GetParam(), backend);
    auto expert = make_scripted_policy(GetParam());
    Observation o = env->reset(9);
    std::vector<Vector> run{o.observation};
    for (int t = 0; t < 50; ++t) {
      o = env->step(expert->act(o)).observation;
      run.push_back(o.observation);
    }
    runs.push_back(run);
  }
  for (std::size_t b = 1; b < runs.size(); ++b) EXPECT_EQ(runs[b], runs[0]) << physics::backend_names()[b];
}

TEST_P(Mazes, GoalMarkerIsADiscOfTheThresholdInThePlane) {
  auto env = make_maze(GetParam());
  env->reset(1);
  const auto markers = env->goal_markers();
  ASSERT_EQ(markers.size(), 1u);
  EXPECT_EQ(markers[0].pose.position.head<2>(), Vector2d(env->desired_goal()));
  EXPECT_EQ(markers[0].pose.position.z(), 0.0);
  EXPECT_EQ(markers[0].shape.size.x(), env->spec().distance_threshold);
  EXPECT_FALSE(markers[0].shape.collides);
}

TEST_P(Mazes, RestoringAWrongTaskStateIsRefused) {
  auto env = make_maze(GetParam());
  env->reset(1);
  EnvState s = env->save_state();
  s.task = {1.0};
  EXPECT_THROW(env->restore_state(s), std::invalid_argument);
}

// The expert reaches every reachable goal: its success rate is the reachable fraction of goals
// (within 0.02 over 1000 seeded goals), 1 on A and B, 72/97 on C.
TEST_P(Mazes, ExpertSucceedsOnEveryReachableGoal) {
  auto env = make_maze(GetParam());
  auto expert = make_scripted_policy(GetParam());
  const MazeLayout& m = env->layout();
  const auto reachable = m.reachable_cells();
  const std::set<std::array<int, 2>> reach(reachable.begin(), reachable.end());
  int successes = 0, reachable_goals = 0, missed_reachable = 0;
  const int episodes = 1000;
  for (int e = 0; e < episodes; ++e) {
    const StepResult r = testing::play_episode(*env, *expert, 1000 + e, e);
    const bool can = reach.count(MazeLayout::cell_of(r.observation.desired_goal)) > 0;
    reachable_goals += can;
    successes += r.is_success;
    missed_reachable += can && !r.is_success;
  }
  const double fraction = static_cast<double>(reachable_goals) / episodes;
  const double rate = static_cast<double>(successes) / episodes;
  EXPECT_EQ(missed_reachable, 0);
  EXPECT_NEAR(rate, fraction, 0.02);
  EXPECT_NEAR(rate, static_cast<double>(reachable.size()) / m.free_cells().size(), 0.05);
  if (GetParam() == "MazeC-v0") {
    EXPECT_LT(rate, 0.8);
  } else {
    EXPECT_GE(rate, 0.98);
  }
}

INSTANTIATE_TEST_SUITE_P(All, Mazes, ::testing::ValuesIn(kMazes), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

TEST(MazeRegistry, AllThreeAreListedWithTheCeilingStated) {
  const auto ids = task_ids();
  for (const auto& id : kMazes) EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id;
  const auto env = make_env("MazeC-v0");
  EXPECT_NE(env->spec().details.find("0.742"), std::string::npos) << env->spec().details;
  EXPECT_EQ(env->spec().max_episode_steps, 50);
  EXPECT_EQ(env->spec().distance_threshold, 0.1);
}

}  // namespace
}  // namespace goalbench::tasks::maze
