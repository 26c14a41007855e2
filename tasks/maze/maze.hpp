// The VDS particle mazes (MazeA-v0, MazeB-v0, MazeC-v0; zzyunzhi/vds ParticleMazeEnv), tasks.md §6:
// a point in [-1, 1]^2 moved by a velocity action in 10 sub-steps of 0.01, stopping dead at the
// first sub-step that would end inside a wall. The walls are static boxes of the scene; whether a
// sub-step ends inside one is decided by a Bullet collision query (physics/collision.hpp).
#pragma once

#include "goalbench/physics/collision.hpp"
#include "goalbench/tasks/env.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace goalbench::tasks::maze {

constexpr int kGrid = 13;
constexpr double kCell = 2.0 / kGrid;

// A 13 x 13 layout: row r top to bottom (the +x0 direction), '#' wall, '.' free, 'S' the start.
struct MazeLayout {
  std::string id;
  std::string details;
  std::array<std::string, kGrid> rows;

  bool is_wall(int r, int c) const { return rows[r][c] == '#'; }
  std::array<int, 2> start_cell() const;
  std::vector<std::array<int, 2>> free_cells() const;  // row-major order, 'S' included
  // The reference's cell lookup: floor((x + 1) / 2 * 13), clipped to [0, 12] per axis.
  static std::array<int, 2> cell_of(const Eigen::Vector2d& x);
  static Eigen::Vector2d cell_centre(int r, int c);
  // Cells reachable from the start through free 4-neighbours (the moves the particle can make).
  std::vector<std::array<int, 2>> reachable_cells() const;
};

const MazeLayout& maze_a();
const MazeLayout& maze_b();
const MazeLayout& maze_c();
// Null if `id` is not a maze.
const MazeLayout* find_maze(const std::string& id);

// The walls as boxes of one static body: each horizontal run of wall cells is one box, plus four
// slabs that fill everything outside [-1, 1]^2 (the reference's clipped lookup makes it wall).
physics::Scene maze_scene(const MazeLayout& layout);

// The task's spec and goals, without a world: Euclidean, 0.1; control_dt 0 (kinematic steps).
TaskSpec task_spec(const MazeLayout& layout);
GoalSpace goal_space(const MazeLayout& layout);

class MazeEnv final : public Env {
 public:
  MazeEnv(const MazeLayout& layout, const EnvOptions& options);

  Vector sample_goal(Rng& rng) const override;
  // A translucent disc of the threshold's radius in the maze plane.
  std::vector<physics::Marker> goal_markers() const override;
  const MazeLayout& layout() const { return layout_; }
  const Eigen::Vector2d& position() const { return position_; }
  // Whether the particle may be at x: no wall contains it (the Bullet query the rule uses).
  bool is_free(const Eigen::Vector2d& x) const;

 protected:
  void initialize_episode(Rng& rng) override;
  void apply_action(const Vector& action) override;
  Vector observation_vector() const override;
  Vector achieved_goal() const override;
  std::vector<double> save_task_state() const override;
  void restore_task_state(const std::vector<double>& state) override;

 private:
  MazeLayout layout_;
  std::unique_ptr<physics::CollisionWorld> walls_;
  std::vector<std::array<int, 2>> free_cells_;
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  int particle_body_ = -1;  // the drawn particle, placed at position_ after every move
  void place_particle();
};

// The scripted expert: a shortest path on the grid (4-neighbours) to the goal's cell, heading for
// the centre of the next cell on it, then straight to the goal; nothing for unreachable goals.
std::unique_ptr<Policy> make_maze_expert(const std::string& id);

}  // namespace goalbench::tasks::maze
