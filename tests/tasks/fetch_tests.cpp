// The Fetch tasks: the reference's numbers, solvability by the scripted experts, and parity with
// the reference MJCF stepped in MuJoCo.
#include "../../tasks/fetch/fetch.hpp"
#include "goalbench/reference/fetch_reference.hpp"
#include "goalbench/reference/reference_env.hpp"
#include "goalbench/tasks/registry.hpp"
#include "expert_rate.hpp"
#include "../reference_assets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace goalbench::tasks {
namespace {

using testing::expert_success_rate;

const std::filesystem::path kReference = reference::reference_dir();


// The scripted experts' rates, seeds 1000..1099. Each bound is the expert's rate on its backend over
// 500 episodes (seed sets 0, 1000, .., 4000 of 100; docs/results.md, "Expert rates over seed sets",
// measured on the physics of 7b899b3, the armature on the joint's own diagonal, and on Bullet with
// the weld's target from down's side of the gripper's quaternion) less three binomial standard
// deviations at 100 episodes, rounded down, so that it holds on other seed sets too: Reach 1.00;
// PickAndPlace 1.000 on Bullet and in single precision, 0.998 on MuJoCo (0.98); Push 0.936 on
// Bullet, 0.916 on MuJoCo, 0.942 in single precision; Slide 0.440, 0.312, 0.212. The
// Slide expert measures its kick and tops it up, so MuJoCo's softer kick (~80% of Bullet's speed)
// costs little. Single precision (bullet-f32) scatters the kicks: the spread of the stopping
// distance along the aim is ~4x double's (docs/results.md).
class FetchExperts : public ::testing::TestWithParam<std::string> {
 protected:
  double required(double bullet, double mujoco, double single_precision) const {
    return GetParam() == "bullet-f32" ? single_precision : GetParam() == "mujoco" ? mujoco : bullet;
  }
};

TEST_P(FetchExperts, ReachSucceeds) { EXPECT_GE(expert_success_rate("FetchReach-v1", 100, GetParam()), 0.99); }
TEST_P(FetchExperts, PushSucceeds) {
  EXPECT_GE(expert_success_rate("FetchPush-v1", 100, GetParam()), required(0.86, 0.83, 0.87));
}
TEST_P(FetchExperts, PickAndPlaceSucceeds) {
  EXPECT_GE(expert_success_rate("FetchPickAndPlace-v1", 100, GetParam()), 0.98);
}
// Slide over 500 episodes: 0.440 on Bullet, 0.312 on MuJoCo (softer kicks), 0.212 in single precision.
TEST_P(FetchExperts, SlideSucceeds) {
  EXPECT_GE(expert_success_rate("FetchSlide-v1", 100, GetParam()), required(0.29, 0.17, 0.08));
}

INSTANTIATE_TEST_SUITE_P(Backends, FetchExperts, ::testing::ValuesIn(physics::backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// The same reset seed starts the same episode on every backend: object and goal agree within 5 mm
// (issue 8), also where the gripper settles pressed on the table (Push, Slide) and the contacts'
// softness decides. One exception, MuJoCo's own: its cylinder-box contact holds the Slide puck ~6 mm
// deep in the table (the reference MJCF does too: height_offset 0.414, FetchReference tests), so
// there the heights differ by that and the rest agrees within 5 mm.
TEST(FetchBackends, SameSeedSameStartOnEveryBackend) {
  for (const std::string id : {"FetchReach-v1", "FetchPush-v1", "FetchSlide-v1", "FetchPickAndPlace-v1"}) {
    const std::vector<std::string> backends = physics::backend_names();
    std::vector<Observation> starts;
    for (const std::string& backend : backends) {
      EnvOptions options;
      options.backend = backend;
      starts.push_back(make_env(id, options)->reset(17));
    }
    for (std::size_t b = 1; b < starts.size(); ++b) {
      Vector achieved = starts[b].achieved_goal, desired = starts[b].desired_goal;
      ASSERT_EQ(desired.size(), starts[0].desired_goal.size());
      if (id == "FetchSlide-v1" && backends[b] == "mujoco") {
        EXPECT_NEAR(achieved[2] - starts[0].achieved_goal[2], -0.006, 0.0015);
        EXPECT_NEAR(desired[2] - starts[0].desired_goal[2], -0.006, 0.0015);
        achieved[2] = starts[0].achieved_goal[2];
        desired[2] = starts[0].desired_goal[2];
      }
      EXPECT_LT((achieved - starts[0].achieved_goal).norm(), 0.005) << id << " on " << backends[b];
      EXPECT_LT((desired - starts[0].desired_goal).norm(), 0.005) << id << " on " << backends[b];
    }
  }
}

TEST(Fetch, ObservationLayoutIsTheReferenceOne) {
  auto env = make_env("FetchPush-v1");
  const Observation o = env->reset(11);
  const Vector& x = o.observation;
  // object - grip, and the achieved goal is the object position.
  EXPECT_TRUE(x.segment<3>(6).isApprox(x.segment<3>(3) - x.head<3>()));
  EXPECT_EQ(o.achieved_goal, x.segment<3>(3));
  // The block starts resting on the table, upright, 0.1 m or more from the gripper in xy.
  EXPECT_NEAR(x[5], 0.425, 2e-3);
  EXPECT_NEAR(x.segment<3>(11).norm(), 0.0, 1e-2);
  EXPECT_GE((x.segment<2>(3) - x.head<2>()).norm(), 0.1);
  // Blocked gripper: fingers at 0.
  EXPECT_EQ(x[9], 0.0);
  EXPECT_EQ(x[10], 0.0);
}

TEST(Fetch, GoalDistributionsHaveTheReferenceRanges) {
  for (const std::string id : {"FetchPush-v1", "FetchSlide-v1", "FetchPickAndPlace-v1", "FetchReach-v1"}) {
    auto env = make_env(id);
    env->reset(0);
    auto& fetch = dynamic_cast<fetch::FetchEnv&>(*env);
    const physics::Vec3 start = fetch.initial_gripper_position();
    const double range = id == "FetchSlide-v1" ? 0.3 : 0.15;
    const double dx = id == "FetchSlide-v1" ? 0.4 : 0.0;
    Rng rng(5);
    int in_air = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vector g = env->sample_goal(rng);
      EXPECT_LE(std::abs(g[0] - start.x() - dx), range + 1e-12) << id;
      EXPECT_LE(std::abs(g[1] - start.y()), range + 1e-12) << id;
      if (id == "FetchReach-v1") {
        EXPECT_LE(std::abs(g[2] - start.z()), range + 1e-12);
      } else {
        EXPECT_GE(g[2], fetch.height_offset() - 1e-12);
        EXPECT_LE(g[2], fetch.height_offset() + 0.45 + 1e-12);
        in_air += g[2] > fetch.height_offset();
      }
    }
    if (id == "FetchPickAndPlace-v1") {
      EXPECT_NEAR(in_air / 2000.0, 0.5, 0.05);
    }
    if (id == "FetchPush-v1" || id == "FetchSlide-v1") {
      EXPECT_EQ(in_air, 0);
    }
  }
}

// One table of gym's parameters serves our tasks and the reference: each task's config and the
// reference's parameters are that table's row.
TEST(Fetch, TasksAndReferenceShareTheParameterTable) {
  for (const fetch::FetchConfig& c :
       {fetch::reach_config(), fetch::push_config(), fetch::slide_config(), fetch::pick_and_place_config()}) {
    const fetch::FetchParams& row = fetch::fetch_params(c.id);
    const fetch::FetchParams& reference = reference::fetch_task_params(c.id);
    for (const fetch::FetchParams* p : {static_cast<const fetch::FetchParams*>(&c), &reference}) {
      EXPECT_EQ(p->has_object, row.has_object) << c.id;
      EXPECT_EQ(p->block_gripper, row.block_gripper) << c.id;
      EXPECT_EQ(p->target_in_the_air, row.target_in_the_air) << c.id;
      EXPECT_EQ(p->gripper_extra_height, row.gripper_extra_height) << c.id;
      EXPECT_EQ(p->obj_range, row.obj_range) << c.id;
      EXPECT_EQ(p->target_range, row.target_range) << c.id;
      EXPECT_EQ(p->target_offset, row.target_offset) << c.id;
      EXPECT_EQ(p->base_slide_x, row.base_slide_x) << c.id;
      EXPECT_EQ(p->object_start, row.object_start) << c.id;
    }
  }
  EXPECT_EQ(fetch::fetch_params().size(), 4u);
  try {
    fetch::fetch_params("FetchFly-v1");
    ADD_FAILURE() << "no exception for an unknown id";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'FetchFly-v1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("FetchPickAndPlace-v1"), std::string::npos) << e.what();
  }
}

TEST(Fetch, PickAndPlaceFingersOpenAndClose) {
  auto env = make_env("FetchPickAndPlace-v1");
  Observation o = env->reset(0);
  Vector open(4);
  open << 0, 0, 0, 1;
  for (int i = 0; i < 5; ++i) o = env->step(open).observation;
  // The finger's upper limit, soft as the reference's; the 4500 N relative servo pushes a few mm past
  // it here, where the reference's armature of 100 absorbs more of the push (0.05004 there).
  EXPECT_NEAR(o.observation[9], 0.05, 5e-3);
  EXPECT_NEAR(o.observation[10], 0.05, 5e-3);
  Vector close(4);
  close << 0, 0, 0, -1;
  for (int i = 0; i < 10; ++i) o = env->step(close).observation;
  EXPECT_LT(o.observation[9], 3e-3);
}

// Gymnasium-Robotics' mocap_set_action makes the target orientation the gripper's quaternion plus
// (1, 0, 1, 0), normalised: a sum of quaternions, which depends on the quaternion's sign. MuJoCo's
// xquat of the gripper lies on down's side (w > 0.7 under random actions, on the reference model
// too), and from there the target is the gripper's tilt from down shrunk to
// 2 atan(sin(a/2) / (cos(a/2) + sqrt 2)) ~ a / 2.4, on the tilt's side: each step pulls the gripper
// part of the way back. Taken from the other side (Bullet gives the same rotation as its negative)
// the sum puts the target past down by ~2.4 times the tilt. On every backend, at every step of two
// random-action episodes: the target the step's weld got from the gripper's pose at its start.
TEST(Fetch, TheWeldTargetPullsTheGripperPartOfTheWayTowardsDown) {
  using physics::Quat;
  const Quat down = fetch::kGripperDown.normalized();
  for (const std::string& backend : physics::backend_names()) {
    EnvOptions options;
    options.backend = backend;
    auto env = make_env("FetchPush-v1", options);
    const int gripper = env->world().scene().articulations[0].require_link("gripper_link");
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> uniform(-1, 1);
    int tilted = 0;
    for (int episode = 0; episode < 2; ++episode) {
      env->reset(7 + episode);
      for (int t = 0; t < env->spec().max_episode_steps; ++t) {
        const Quat before = env->world().frame_pose(physics::FrameRef::of_link(0, gripper)).orientation;
        if (backend == "mujoco") {
          EXPECT_GT(before.coeffs().dot(down.coeffs()), 0.7) << "MuJoCo's own hemisphere";
        }
        Vector action(4);
        for (int k = 0; k < 4; ++k) action[k] = uniform(rng);
        const StepResult r = env->step(action);
        const Quat target = env->world().weld_target(0).orientation;
        const double tilt = before.angularDistance(down);
        if (tilt < 1e-5) continue;
        ++tilted;
        const double pulled = 2 * std::atan2(std::sin(tilt / 2), std::cos(tilt / 2) + std::sqrt(2.0));
        EXPECT_NEAR(target.angularDistance(down), pulled, 1e-9) << backend << ", step " << t;
        EXPECT_NEAR(target.angularDistance(before), tilt - pulled, 1e-9) << backend << ", step " << t;
        if (r.terminated || r.truncated) break;
      }
    }
    EXPECT_GT(tilted, 50) << backend << ": the gripper never tilted, so nothing was tested";
  }
}

// The object's rise over an episode the robot never touches (zero actions; the block starts at
// least 10 cm from the gripper), from its height at the reset.
double untouched_object_rise(Env& env, std::uint64_t seed, double* largest_fall) {
  const Observation start = env.reset(seed);
  double previous = start.achieved_goal.z();
  *largest_fall = 0;
  Observation obs = start;
  for (int t = 0; t < env.spec().max_episode_steps; ++t) {
    obs = env.step(Vector::Zero(4)).observation;
    *largest_fall = std::max(*largest_fall, previous - obs.achieved_goal.z());
    previous = obs.achieved_goal.z();
  }
  return obs.achieved_goal.z() - start.achieved_goal.z();
}

// The reference's block starts each episode 0.082 mm short of where it rests and rises to it
// (FetchConfig::object_start_below_rest; measured on FetchReference, 0.424702 -> 0.424784 m), so an
// untouched episode's block gains 9.81 x 0.082e-3 = 8.0e-4 J/kg of potential energy, which is what
// energy-based replay weighs it by (docs/results.md, "FetchPush's learning speed"): resting at the
// start, as ours did, it gains nothing and is never replayed. (Slide's puck starts at rest there and
// sinks by some micrometres, here too, which gives no energy.)
TEST(Fetch, AnUntouchedBlockRisesByWhatTheReferencesSettlingLeft) {
  for (const std::string& backend : physics::backend_names()) {
    for (const std::string task : {"FetchPush-v1", "FetchPickAndPlace-v1"}) {
      EnvOptions options;
      options.backend = backend;
      auto env = make_env(task, options);
      const double expected = 0.082e-3;
      for (std::uint64_t seed : {3u, 4u, 5u}) {
        double fall = 0;
        const double rise = untouched_object_rise(*env, seed, &fall);
        EXPECT_NEAR(rise, expected, 0.008e-3) << task << " on " << backend << ", seed " << seed;
        EXPECT_LT(fall, 1e-6) << task << " on " << backend << ", seed " << seed << ": the object sank on its way";
      }
    }
  }
}

class FetchParity : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    GOALBENCH_REQUIRE_REFERENCE();
  }
};

// Our settled gripper starts where the reference's does (tasks.md §3.6), on every backend: within
// 5 mm, also for Push and Slide, where it is pressed into the table and the contacts' softness
// decides.
TEST_P(FetchParity, InitialGripperPositionMatchesTheReference) {
  reference::FetchReference ref({GetParam(), kReference});
  for (const std::string& backend : physics::backend_names()) {
    EnvOptions options;
    options.backend = backend;
    auto env = make_env(GetParam(), options);
    const auto& fetch = dynamic_cast<const fetch::FetchEnv&>(*env);
    const double error = (fetch.initial_gripper_position() - ref.initial_gripper_xpos()).norm();
    EXPECT_LT(error, 0.005) << backend << ": ours " << fetch.initial_gripper_position().transpose() << " reference "
                            << ref.initial_gripper_xpos().transpose();
  }
}

// The same rise on the original model, against ours on every backend (Push and PickAndPlace).
TEST_P(FetchParity, AnUntouchedObjectRisesAsTheReferencesDoes) {
  if (GetParam() == "FetchReach-v1" || GetParam() == "FetchSlide-v1") GTEST_SKIP() << "no block (Slide's puck starts at rest)";
  auto ref = reference::make_reference_env(GetParam(), EnvOptions{}, kReference);
  double fall = 0;
  const double reference_rise = untouched_object_rise(*ref, 3, &fall);
  for (const std::string& backend : physics::backend_names()) {
    EnvOptions options;
    options.backend = backend;
    auto env = make_env(GetParam(), options);
    EXPECT_NEAR(untouched_object_rise(*env, 3, &fall), reference_rise, 0.01e-3) << backend;
  }
}

INSTANTIATE_TEST_SUITE_P(Fetch, FetchParity,
                         ::testing::Values("FetchReach-v1", "FetchPush-v1", "FetchSlide-v1", "FetchPickAndPlace-v1"),
                         [](const auto& info) { return info.param.substr(5, info.param.size() - 8); });

// A constant action moves our gripper by what it moves the reference's, in free space.
TEST(FetchParityMotion, ConstantActionsMoveTheGripperAsTheReferenceDoes) {
  GOALBENCH_REQUIRE_REFERENCE();
  const std::vector<std::pair<Eigen::Vector4d, int>> cases = {
      {Eigen::Vector4d(1, 0, 0, 0), 4}, {Eigen::Vector4d(0, 1, 0, 0), 8}, {Eigen::Vector4d(0, 0, 1, 0), 6},
      {Eigen::Vector4d(-0.5, 0.5, -0.5, 0), 5}};
  for (const auto& [action, steps] : cases) {
    auto env = make_env("FetchReach-v1");
    reference::FetchReference ref({"FetchReach-v1", kReference});
    env->reset(0);
    ref.reset();
    const auto& fetch = dynamic_cast<const fetch::FetchEnv&>(*env);
    const physics::Vec3 ours0 = fetch.grip_position(), ref0 = ref.grip_position();
    for (int t = 0; t < steps; ++t) {
      env->step(action);
      ref.step(action);
    }
    const physics::Vec3 ours = fetch.grip_position() - ours0, theirs = ref.grip_position() - ref0;
    EXPECT_LT((ours - theirs).norm(), 0.1 * theirs.norm() + 0.002)
        << "action " << action.transpose() << ": ours " << ours.transpose() << " reference " << theirs.transpose();
  }
}

}  // namespace
}  // namespace goalbench::tasks

namespace goalbench::tasks {
namespace {

// Our scene description compiled for MuJoCo against the reference MJCF, both in libmujoco: the same
// open-loop actions move the grippers alike (1 cm RMS over 25 steps). This measures the fidelity of
// the description apart from the engine difference.
TEST(FetchMujocoFidelity, GripperFollowsTheReferenceUnderTheSameActions) {
  const auto names = physics::backend_names();
  if (std::find(names.begin(), names.end(), "mujoco") == names.end()) GTEST_SKIP() << "no mujoco backend";
  GOALBENCH_REQUIRE_REFERENCE();
  for (const std::string id : {"FetchReach-v1", "FetchPush-v1", "FetchPickAndPlace-v1"}) {
    EnvOptions options;
    options.backend = "mujoco";
    auto env = make_env(id, options);
    reference::FetchReference ref({id, kReference});
    env->reset(0);
    ref.reset();
    const auto& fetch = dynamic_cast<const fetch::FetchEnv&>(*env);
    Rng rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double squared = 0;
    for (int t = 0; t < 25; ++t) {
      const Eigen::Vector4d a(u(rng), u(rng), u(rng), 0.0);
      env->step(a);
      ref.step(a);
      squared += (fetch.grip_position() - ref.grip_position()).squaredNorm();
    }
    EXPECT_LT(std::sqrt(squared / 25), 0.01) << id;
  }
}

}  // namespace
}  // namespace goalbench::tasks

namespace goalbench::tasks {
namespace {

// The observation's velocity and rotation entries against the reference env under the same actions,
// entry by entry (tasks.md §3.4: velocities × dt = 0.04 s, the object's Euler angles as mat2euler).
// Both objects are turned to a known yaw where they rest, so the Euler angles are not zero, and the
// gripper moves in free space, up and away from the object, where the engines agree best. Entries
// per step: [what, first index, count, tolerance]; the velocities are metres (radians) per control
// step, so a velocity left unscaled by dt is 25 times too large and an Euler angle left at zero is
// off by the yaw.
struct ObservationEntries {
  std::string what;
  int first, count;
  double tolerance;
};

TEST(FetchObservationParity, VelocitiesAndEulerAnglesFollowTheReferenceEntryByEntry) {
  GOALBENCH_REQUIRE_REFERENCE();
  constexpr double kYaw = 0.6;  // rad, about the vertical: the cube rests on a face either way
  const std::vector<Eigen::Vector4d> actions = {{0, 0, 1, 0}, {0, 0, 1, 0}, {0, 0, 0.5, 0}, {1, 0, 0, 0},
                                                {1, 0, 0, 0}, {0.5, 0.5, 0, 0}, {0, 1, 0, 0}, {0, 0, -0.5, 0},
                                                {0, 0, 0, 0}, {0, 0, 0, 0}};
  for (const std::string id : {"FetchReach-v1", "FetchPush-v1", "FetchPickAndPlace-v1"}) {
    SCOPED_TRACE(id);
    const bool reach = id == "FetchReach-v1";
    auto env = make_env(id);
    reference::FetchReference ref({id, kReference});
    const Observation start = env->reset(3);
    std::vector<ObservationEntries> entries;
    if (reach) {
      entries = {{"gripper velocity", 5, 3, 4e-3}, {"finger velocity", 8, 2, 1e-3}};
      ref.reset();
    } else {
      entries = {{"object Euler angles", 11, 3, 0.01}, {"object velocity - gripper velocity", 14, 3, 4e-3},
                 {"object angular velocity", 17, 3, 2e-3}, {"gripper velocity", 20, 3, 4e-3},
                 {"finger velocity", 23, 2, 1e-3}};
      const Eigen::Vector3d object = start.observation.segment<3>(3);
      ref.reset(&object);
      const Eigen::Quaterniond turn(Eigen::AngleAxisd(kYaw, Eigen::Vector3d::UnitZ()));
      ref.set_object_orientation(Eigen::Vector4d(turn.w(), turn.x(), turn.y(), turn.z()));
      const int body = env->world().scene().body_index("object0");
      physics::Pose pose = env->world().frame_pose(physics::FrameRef::of_body(body));
      pose.orientation = turn * pose.orientation;
      env->world().set_body_state(body, pose);
    }
    // Moving away from the object in x: flip the x actions if the object lies in +x of the gripper.
    const double away = !reach && start.observation[6] > 0 ? -1.0 : 1.0;
    for (std::size_t t = 0; t < actions.size(); ++t) {
      Eigen::Vector4d a = actions[t];
      a[0] *= away;
      const Vector ours = env->step(a).observation.observation;
      ref.step(a);
      const Eigen::VectorXd theirs = ref.observation();
      ASSERT_EQ(ours.size(), theirs.size());
      for (const ObservationEntries& e : entries)
        for (int i = e.first; i < e.first + e.count; ++i)
          EXPECT_NEAR(ours[i], theirs[i], e.tolerance) << e.what << " [" << i << "] at step " << t;
      if (!reach) {  // the known yaw, independently of both implementations' mat2euler
        EXPECT_NEAR(ours[13], kYaw, 0.01) << "step " << t;
        EXPECT_NEAR(theirs[13], kYaw, 0.01) << "step " << t;
      }
    }
  }
}

}  // namespace
}  // namespace goalbench::tasks
