#include "maze.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace goalbench::tasks::maze {

using Eigen::Vector2d;

namespace {

constexpr int kSubsteps = 10;         // collision checks per env step
constexpr double kSubstepMove = 0.01; // dt 0.1 split in 10: x += a * 0.01
constexpr double kThreshold = 0.1;
constexpr int kEpisodeSteps = 50;
constexpr double kWallHalfHeight = 0.05;  // drawn height of the walls; queries are at z = 0

MazeLayout make_layout(std::string id, std::string details, std::array<std::string, kGrid> rows) {
  MazeLayout m{std::move(id), std::move(details), std::move(rows)};
  int starts = 0;
  for (const auto& row : m.rows) {
    if (row.size() != static_cast<std::size_t>(kGrid)) throw std::logic_error(m.id + ": a layout row is not 13 wide");
    starts += static_cast<int>(std::count(row.begin(), row.end(), 'S'));
  }
  if (starts != 1) throw std::logic_error(m.id + ": a layout needs exactly one start");
  return m;
}

}  // namespace

std::array<int, 2> MazeLayout::start_cell() const {
  for (int r = 0; r < kGrid; ++r)
    for (int c = 0; c < kGrid; ++c)
      if (rows[r][c] == 'S') return {r, c};
  throw std::logic_error(id + ": no start");
}

std::vector<std::array<int, 2>> MazeLayout::free_cells() const {
  std::vector<std::array<int, 2>> cells;
  for (int r = 0; r < kGrid; ++r)
    for (int c = 0; c < kGrid; ++c)
      if (!is_wall(r, c)) cells.push_back({r, c});
  return cells;
}

std::array<int, 2> MazeLayout::cell_of(const Vector2d& x) {
  std::array<int, 2> cell{};
  for (int i = 0; i < 2; ++i)
    cell[i] = std::clamp(static_cast<int>(std::floor((x[i] + 1.0) / 2.0 * kGrid)), 0, kGrid - 1);
  return cell;
}

Vector2d MazeLayout::cell_centre(int r, int c) { return Vector2d((r + 0.5) * kCell - 1.0, (c + 0.5) * kCell - 1.0); }

std::vector<std::array<int, 2>> MazeLayout::reachable_cells() const {
  std::vector<std::array<int, 2>> out;
  std::array<std::array<bool, kGrid>, kGrid> seen{};
  std::deque<std::array<int, 2>> queue{start_cell()};
  seen[queue.front()[0]][queue.front()[1]] = true;
  while (!queue.empty()) {
    const auto [r, c] = queue.front();
    queue.pop_front();
    out.push_back({r, c});
    for (const auto& [dr, dc] : {std::array<int, 2>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nr = r + dr, nc = c + dc;
      if (nr < 0 || nc < 0 || nr >= kGrid || nc >= kGrid || is_wall(nr, nc) || seen[nr][nc]) continue;
      seen[nr][nc] = true;
      queue.push_back({nr, nc});
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

const MazeLayout& maze_a() {
  static const MazeLayout m = make_layout(
      "MazeA-v0", "VDS particle maze A: reach a 2-D goal through 100 free cells, all reachable (zzyunzhi/vds)",
      {"#############", "#S.#........#", "#..#........#", "#..#..####..#", "#.....#.....#", "#.....#.....#",
       "#..#..#..#..#", "#..#.....#..#", "#..#.....#..#", "#..#..#..#..#", "#.....#.....#", "#.....#.....#",
       "#############"});
  return m;
}

const MazeLayout& maze_b() {
  static const MazeLayout m = make_layout(
      "MazeB-v0", "VDS particle maze B: reach a 2-D goal through 99 free cells, all reachable (zzyunzhi/vds)",
      {"#############", "#..........S#", "#...........#", "#..#######..#", "#........#..#", "#........#..#",
       "#..#.....#..#", "#..#.....#..#", "#..#.....#..#", "#..#######..#", "#...........#", "#...........#",
       "#############"});
  return m;
}

const MazeLayout& maze_c() {
  static const MazeLayout m = make_layout(
      "MazeC-v0",
      "VDS particle maze C: 97 free cells, 25 of them in a sealed room: goals there are unreachable, "
      "so the best success rate is 72/97 = 0.742 (zzyunzhi/vds)",
      {"#############", "#...........#", "#...........#", "#..#######..#", "#..#.....#..#", "#..#.....#..#",
       "#..#.....#..#", "#..#.....#..#", "#..#.....#..#", "#..#######..#", "#...........#", "#S..........#",
       "#############"});
  return m;
}

const MazeLayout* find_maze(const std::string& id) {
  for (const MazeLayout* m : {&maze_a(), &maze_b(), &maze_c()})
    if (m->id == id) return m;
  return nullptr;
}

physics::Scene maze_scene(const MazeLayout& layout) {
  physics::Scene scene;
  scene.gravity = physics::Vec3::Zero();
  scene.timestep = 0.01;  // nothing is integrated; the particle moves kinematically
  physics::Body walls;
  walls.name = "walls";
  walls.is_static = true;
  auto add_box = [&](double x0, double x1, double y0, double y1) {
    physics::Shape box;
    box.type = physics::ShapeType::Box;
    box.size = physics::Vec3((x1 - x0) / 2, (y1 - y0) / 2, kWallHalfHeight);
    box.local.position = physics::Vec3((x0 + x1) / 2, (y0 + y1) / 2, 0.0);
    box.rgba = {0.45f, 0.45f, 0.5f, 1.0f};
    box.name = "wall";
    walls.collision.push_back(box);
  };
  for (int r = 0; r < kGrid; ++r) {
    for (int c = 0; c < kGrid;) {
      if (!layout.is_wall(r, c)) {
        ++c;
        continue;
      }
      int end = c;
      while (end + 1 < kGrid && layout.is_wall(r, end + 1)) ++end;
      add_box(r * kCell - 1.0, (r + 1) * kCell - 1.0, c * kCell - 1.0, (end + 1) * kCell - 1.0);
      c = end + 1;
    }
  }
  // Outside the square the reference's clipped lookup lands on the border cells, which are walls.
  constexpr double kFar = 100.0;
  add_box(-kFar, -1.0, -kFar, kFar);
  add_box(1.0, kFar, -kFar, kFar);
  add_box(-1.0, 1.0, -kFar, -1.0);
  add_box(-1.0, 1.0, 1.0, kFar);
  walls.visual.assign(walls.collision.begin(), walls.collision.end() - 4);
  scene.bodies.push_back(walls);
  // The particle, placed by the task at every step so that a renderer shows it like any body. The
  // wall rule is the collision query, not contact: its shape (which Bullet needs on a moving body)
  // is excluded from contact with the walls, and no physics step runs.
  physics::Body particle;
  particle.name = "particle";
  particle.inertial.mass = 1.0;
  particle.inertial.inertia = physics::Mat3::Identity() * 1e-3;
  physics::Shape dot;
  dot.type = physics::ShapeType::Sphere;
  dot.size = physics::Vec3(0.03, 0.0, 0.0);
  dot.rgba = {0.1f, 0.35f, 0.9f, 1.0f};
  dot.collides = false;
  dot.name = "particle";
  particle.visual.push_back(dot);
  dot.collides = true;
  particle.collision.push_back(dot);
  scene.bodies.push_back(particle);
  scene.contact_exclusions.push_back({physics::FrameRef::of_body(0), physics::FrameRef::of_body(1)});
  physics::Camera top;  // straight down, row 0 at the top of the picture as the layouts are drawn
  top.name = "default";
  top.distance = 3.2;
  top.azimuth = 0.0;
  top.elevation = -90.0;
  scene.cameras.push_back(top);
  return scene;
}

TaskSpec task_spec(const MazeLayout& layout) {
  TaskSpec s;
  s.id = layout.id;
  s.observation_dim = 2;
  s.goal_dim = 2;
  s.action_dim = 2;
  s.max_episode_steps = kEpisodeSteps;
  s.substeps = 0;  // no dynamics: the 10 collision sub-steps happen in the action
  s.distance_threshold = kThreshold;
  s.terminate_on_success = false;
  s.details = layout.details;
  return s;
}

GoalSpace goal_space(const MazeLayout& layout) { return GoalSpace(layout.id, 2, kThreshold); }

MazeEnv::MazeEnv(const MazeLayout& layout, const EnvOptions& options)
    : Env(task_spec(layout), maze::goal_space(layout), options), layout_(layout), free_cells_(layout.free_cells()) {
  const physics::Scene scene = maze_scene(layout_);
  build_world(scene);  // the walls, for drawing and for the backends; they never move
  walls_ = std::make_unique<physics::CollisionWorld>(scene);
  particle_body_ = scene.body_index("particle");
  initialize_episode(rng());
}

bool MazeEnv::is_free(const Vector2d& x) const { return !walls_->contains(physics::Vec3(x.x(), x.y(), 0.0)); }

void MazeEnv::initialize_episode(Rng&) {
  const auto [r, c] = layout_.start_cell();
  position_ = MazeLayout::cell_centre(r, c);
  place_particle();
}

void MazeEnv::place_particle() {
  physics::Pose pose;
  pose.position = physics::Vec3(position_.x(), position_.y(), 0.0);
  world().set_body_state(particle_body_, pose);
}

Vector MazeEnv::sample_goal(Rng& rng) const {
  // A free cell uniformly (the start cell included), then a uniform point inside it.
  std::uniform_int_distribution<std::size_t> pick(0, free_cells_.size() - 1);
  const auto [r, c] = free_cells_[pick(rng)];
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vector goal(2);
  goal[0] = (r + u(rng)) * kCell - 1.0;
  goal[1] = (c + u(rng)) * kCell - 1.0;
  return goal;
}

void MazeEnv::apply_action(const Vector& action) {
  // Sub-steps of a * 0.01; the first one that would end inside a wall is refused and the particle
  // stops there for the rest of the step (no sliding, no bounce: the VDS rule).
  const Vector2d a = action.head<2>();
  for (int k = 0; k < kSubsteps; ++k) {
    const Vector2d next = position_ + a * kSubstepMove;
    if (!is_free(next)) break;
    position_ = next;
  }
  place_particle();
}

Vector MazeEnv::observation_vector() const { return position_; }
Vector MazeEnv::achieved_goal() const { return position_; }

std::vector<double> MazeEnv::save_task_state() const { return {position_.x(), position_.y()}; }

void MazeEnv::restore_task_state(const std::vector<double>& state) {
  if (state.size() != 2)
    throw std::invalid_argument(spec().id + ": restore: the task state has " + std::to_string(state.size()) +
                                " values, a maze's has 2");
  position_ = Vector2d(state[0], state[1]);
}

std::vector<physics::Marker> MazeEnv::goal_markers() const {
  physics::Marker marker;
  marker.pose.position = physics::Vec3(desired_goal()[0], desired_goal()[1], 0.0);
  marker.shape.type = physics::ShapeType::Cylinder;
  marker.shape.size = physics::Vec3(kThreshold, 0.002, 0.0);
  marker.shape.rgba = {1.0f, 0.0f, 0.0f, 0.5f};
  marker.shape.collides = false;
  marker.shape.name = "goal";
  return {marker};
}

// ---------------------------------------------------------------------------------------------
// The expert.

namespace {

class MazeExpert final : public Policy {
 public:
  explicit MazeExpert(const MazeLayout& layout) : layout_(layout) {}

  Vector act(const Observation& o) override {
    const Vector2d x = o.observation.head<2>(), goal = o.desired_goal.head<2>();
    const auto goal_cell = MazeLayout::cell_of(goal);
    if (goal_cell != goal_cell_ || !have_field_) plan(goal_cell);
    const auto [r, c] = MazeLayout::cell_of(x);
    Vector2d target = goal;
    if (std::array<int, 2>{r, c} != goal_cell) {
      const int here = distance_[r][c];
      if (here < 0) return Vector::Zero(2);  // the goal cannot be reached from here
      // The neighbour one step nearer the goal; its centre keeps the path inside the two cells.
      for (const auto& [dr, dc] : {std::array<int, 2>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nr = r + dr, nc = c + dc;
        if (nr < 0 || nc < 0 || nr >= kGrid || nc >= kGrid) continue;
        if (distance_[nr][nc] == here - 1) {
          target = MazeLayout::cell_centre(nr, nc);
          // The goal's own cell: aim at the goal at once (the two cells make one rectangle).
          if (std::array<int, 2>{nr, nc} == goal_cell) target = goal;
          break;
        }
      }
    }
    // Along the straight line to the target, at most 0.1 per axis in one step, never past it.
    const Vector2d delta = target - x;
    const double largest = delta.cwiseAbs().maxCoeff();
    Vector a(2);
    a = largest <= 0.1 ? Vector2d(delta / 0.1) : Vector2d(delta / largest);
    return a;
  }

 private:
  // Breadth-first distances (in cells) to the goal cell over free 4-neighbours.
  void plan(const std::array<int, 2>& goal_cell) {
    goal_cell_ = goal_cell;
    have_field_ = true;
    for (auto& row : distance_) row.fill(-1);
    if (layout_.is_wall(goal_cell[0], goal_cell[1])) return;
    std::deque<std::array<int, 2>> queue{goal_cell};
    distance_[goal_cell[0]][goal_cell[1]] = 0;
    while (!queue.empty()) {
      const auto [r, c] = queue.front();
      queue.pop_front();
      for (const auto& [dr, dc] : {std::array<int, 2>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nr = r + dr, nc = c + dc;
        if (nr < 0 || nc < 0 || nr >= kGrid || nc >= kGrid || layout_.is_wall(nr, nc) || distance_[nr][nc] >= 0)
          continue;
        distance_[nr][nc] = distance_[r][c] + 1;
        queue.push_back({nr, nc});
      }
    }
  }

  const MazeLayout& layout_;
  std::array<int, 2> goal_cell_{-1, -1};
  bool have_field_ = false;
  std::array<std::array<int, kGrid>, kGrid> distance_{};
};

}  // namespace

std::unique_ptr<Policy> make_maze_expert(const std::string& id) {
  const MazeLayout* layout = find_maze(id);
  if (!layout) return nullptr;
  return std::make_unique<MazeExpert>(*layout);
}

}  // namespace goalbench::tasks::maze
