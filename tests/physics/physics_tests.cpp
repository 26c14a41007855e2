// The physics layer: the scene description compiled by a backend behaves as the description says.
#include "goalbench/physics/world.hpp"
#include "scene_builders.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

namespace goalbench::physics {
namespace {

using namespace testing;

Body falling_box(const Vec3& position) { return free_box("box", position, 0.025); }

// A two-link arm on a fixed base: a revolute shoulder about y, then a prismatic slide along x.
Articulation arm() {
  Articulation a;
  a.name = "arm";
  Link base;
  base.name = "base";
  a.links.push_back(base);
  Link upper;
  upper.name = "upper";
  upper.parent = 0;
  upper.joint.name = "shoulder";
  upper.joint.type = JointType::Revolute;
  upper.joint.axis = Vec3::UnitY();
  upper.joint.origin.position = Vec3(0, 0, 1.0);
  upper.inertial = solid_box(2.0, Vec3(0.25, 0.02, 0.02));
  upper.inertial.com = Vec3(0.25, 0, 0);
  upper.collision.push_back(box(Vec3(0.25, 0.02, 0.02)));
  upper.collision.back().local.position = Vec3(0.25, 0, 0);
  a.links.push_back(upper);
  Link slider;
  slider.name = "slider";
  slider.parent = 1;
  slider.joint.name = "slide";
  slider.joint.type = JointType::Prismatic;
  slider.joint.axis = Vec3::UnitX();
  slider.joint.origin.position = Vec3(0.5, 0, 0);
  slider.joint.limits = std::array<double, 2>{-0.1, 0.1};
  slider.inertial = solid_box(0.5, Vec3::Constant(0.03));
  slider.collision.push_back(box(Vec3::Constant(0.03)));
  a.links.push_back(slider);
  return a;
}

// Every behaviour below is asserted on every backend this build knows.
class Physics : public ::testing::TestWithParam<std::string> {
 protected:
  // Positions resolve to ~1e-7 in single precision ("bullet-f32"), ~1e-15 in double.
  double resolution() const { return GetParam() == "bullet-f32" ? 1e-6 : 1e-9; }
  // Iterative results (a weld settling over 1000 steps) converge ~100x looser in single precision.
  double convergence() const { return GetParam() == "bullet-f32" ? 1e-2 : 1e-4; }
};

INSTANTIATE_TEST_SUITE_P(Backends, Physics, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;  // "bullet-f32" -> "bullet_f32"
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

Scene drop_scene() {
  Scene s;
  s.bodies.push_back(floor_body());
  s.bodies.push_back(falling_box(Vec3(0, 0, 0.3)));
  s.articulations.push_back(arm());
  s.articulations[0].base_pose.position = Vec3(0.5, 0.5, 0);
  return s;
}

TEST_P(Physics, BoxComesToRestOnTheFloorAndTouchesIt) {
  auto world = make_world(drop_scene(), GetParam());
  for (int i = 0; i < 10; ++i) world->step(50);  // 1 s
  const Pose pose = world->frame_pose(FrameRef::of_body(1));
  EXPECT_NEAR(pose.position.z(), 0.025, 1e-3);
  EXPECT_LT(world->frame_velocity(FrameRef::of_body(1)).linear.norm(), 1e-3);
  int touching = 0;
  for (const Contact& c : world->contacts())
    if ((c.a == FrameRef::of_body(1) && c.b == FrameRef::of_body(0)) ||
        (c.b == FrameRef::of_body(1) && c.a == FrameRef::of_body(0)))
      ++touching;
  EXPECT_GE(touching, 3);  // a box rests on several points
}

// An egg (semi-axes 3, 3, 4 cm) rests at the height of the semi-axis it stands on: upright, and on
// its side. Upright is an unstable balance (the tip's radius of curvature, 0.03^2 / 0.04 = 2.25 cm,
// is below the centre's 4 cm): MuJoCo's exact symmetry keeps it there, and Bullet's iterative
// solver tips it within a second or two, so the height is read once the drop has settled.
TEST_P(Physics, EllipsoidRestsOnTheFloorAtItsSemiAxis) {
  // (tilt, height, steps): on its side it rocks along its long axis for a while after the drop.
  for (const auto& [tilt, height, steps] : std::vector<std::tuple<double, double, int>>{{0.0, 0.04, 250}, {M_PI / 2, 0.03, 1000}}) {
    Scene s;
    s.bodies.push_back(floor_body());
    Body egg;
    egg.name = "egg";
    egg.pose = {Vec3(0, 0, 0.1), Quat(Eigen::AngleAxisd(tilt, Vec3::UnitX()))};
    egg.inertial.mass = 0.15;
    egg.inertial.inertia = Mat3::Identity() * 1e-4;
    Shape shape;
    shape.type = ShapeType::Ellipsoid;
    shape.size = Vec3(0.03, 0.03, 0.04);
    egg.collision.push_back(shape);
    s.bodies.push_back(egg);
    auto world = make_world(s, GetParam());
    world->step(steps);  // 0.5 s, 2 s
    EXPECT_NEAR(world->frame_pose(FrameRef::of_body(1)).position.z(), height, 1.5e-3) << "tilt " << tilt;
  }
}

// A box sent sliding at 1 m/s on a floor, friction 0.1: its deceleration over 0.2 s at a heading.
double sliding_deceleration(FrictionCone cone, double heading, const std::string& backend) {
  Scene s;
  s.friction_cone = cone;
  s.bodies.push_back(floor_body());
  s.bodies.push_back(free_box("box", Vec3(0, 0, 0.025), 0.025));
  for (Body& b : s.bodies) b.collision[0].material.sliding_friction = 0.1;
  auto world = make_world(s, backend);
  world->step(250);  // settle
  const Pose pose = world->frame_pose(FrameRef::of_body(1));
  world->set_body_state(1, pose, {Vec3(std::cos(heading), std::sin(heading), 0), Vec3::Zero()});
  world->step(100);
  return (1 - world->frame_velocity(FrameRef::of_body(1)).linear.norm()) / 0.2;
}

// MuJoCo's pyramidal cone (the Fetch and hand models') slows a body sliding along the diagonal of
// its contact frame's axes by mu g / sqrt(2), along an axis by mu g; the elliptic cone by mu g in
// every direction. Every backend reproduces both.
TEST_P(Physics, FrictionConeShapesTheSlidingDecelerationByHeading) {
  const double mu_g = 0.1 * 9.81;
  EXPECT_NEAR(sliding_deceleration(FrictionCone::Pyramidal, 0.0, GetParam()), mu_g, 0.05);
  EXPECT_NEAR(sliding_deceleration(FrictionCone::Pyramidal, M_PI / 4, GetParam()), mu_g / std::sqrt(2.0), 0.05);
  EXPECT_NEAR(sliding_deceleration(FrictionCone::Pyramidal, M_PI / 2, GetParam()), mu_g, 0.05);
  EXPECT_NEAR(sliding_deceleration(FrictionCone::Elliptic, 0.0, GetParam()), mu_g, 0.05);
  EXPECT_NEAR(sliding_deceleration(FrictionCone::Elliptic, M_PI / 4, GetParam()), mu_g, 0.05);
}

TEST_P(Physics, ContactsAreReportedRightAfterARestore) {
  auto world = make_world(drop_scene(), GetParam());
  world->step(500);  // the box rests on the floor
  const std::size_t resting = world->contacts().size();
  ASSERT_GE(resting, 3u);
  const State saved = world->save();
  world->set_body_state(1, Pose{Vec3(0, 0, 0.5), Quat::Identity()});  // lifted: no contact
  EXPECT_EQ(world->contacts().size(), 0u);
  world->restore(saved);
  EXPECT_EQ(world->contacts().size(), resting);
  // Looking did not change what follows: the same steps give the same state as without it.
  auto other = make_world(drop_scene(), GetParam());
  other->step(500);
  world->step(20);
  other->step(20);
  EXPECT_EQ(world->save().values, other->save().values);
}

// Under MuJoCo's law a contact's depth is a force (K d r), so a backend must report the shapes'
// true overlap, as MuJoCo's analytic colliders do. A finger's phalanx (a capsule, r 1 cm) and a
// sphere against a block (half 2.5 cm): on its top face, lying flat and tilted so that one end's cap
// is lowest; across an edge, at 45 degrees to both faces; and a sphere at a corner; at overlaps of
// 1, 0.3 and 0.05 mm, which elementary geometry gives. (Bullet's box with a margin is rounded at
// its edges and corners by it: 0.41 and 0.73 mm off there, as bullet-f32 keeps it.)
TEST_P(Physics, ContactDepthIsTheShapesTrueOverlap) {
  const double half = 0.025, r = 0.01, half_length = 0.02;
  enum class Where { Face, FaceTilted, Edge, Corner };
  for (const double gap : {-0.001, -0.0003, -0.00005})
    for (const Where where : {Where::Face, Where::FaceTilted, Where::Edge, Where::Corner})
      for (const bool capsule : {true, false}) {
        if (where == Where::Corner && capsule) continue;
        if (where == Where::FaceTilted && !capsule) continue;
        Scene s;
        s.gravity = Vec3::Zero();
        Body block = free_box("block", Vec3::Zero(), half);
        block.inertial = solid_box(0.18, Vec3::Constant(half));
        s.bodies.push_back(block);
        Body finger;
        finger.name = "finger";
        finger.is_static = true;
        Shape shape;
        shape.type = capsule ? ShapeType::Capsule : ShapeType::Sphere;
        shape.size = Vec3(r, capsule ? half_length : 0.0, 0);
        finger.collision.push_back(shape);
        // The nearest sphere centre of the finger (a cap's, or the sphere's), r + gap from the
        // nearest point of the block, and the capsule's axis through it.
        Vec3 centre;
        Quat axis = Quat::Identity();  // the capsule's z
        switch (where) {
          case Where::Face:  // axis along x over the top face
            centre = Vec3(-half_length, 0, half + r + gap);
            axis = Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()));
            break;
          case Where::FaceTilted:  // axis from x towards +z by 0.3 rad: the -x cap lowest
            centre = Vec3(0, 0, half + r + gap);
            axis = Quat(Eigen::AngleAxisd(M_PI / 2 - 0.3, Vec3::UnitY()));
            break;
          case Where::Edge:  // over the edge x = z = half, axis along y
            centre = Vec3(half, 0, half) + (r + gap) * Vec3(1, 0, 1).normalized();
            axis = Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
            break;
          case Where::Corner:
            centre = Vec3::Constant(half) + (r + gap) * Vec3::Ones().normalized();
            break;
        }
        finger.pose = Pose{capsule && where != Where::Edge ? centre + axis * Vec3(0, 0, half_length) : centre, axis};
        s.bodies.push_back(finger);
        auto world = make_world(s, GetParam());
        world->set_body_state(0, Pose{Vec3::Zero(), Quat::Identity()});
        double deepest = 1;
        for (const Contact& c : world->contacts()) deepest = std::min(deepest, c.distance);
        // bullet-f32 keeps Bullet's margin of 1 mm on boxes (physics/bullet/bullet_shapes.cpp):
        // its edges and corners are that much rounded, which it must be exactly where they overlap.
        const double rounded = GetParam() != "bullet-f32" ? 0.0
                               : where == Where::Edge ? (std::sqrt(2.0) - 1) * 0.001
                               : where == Where::Corner ? (std::sqrt(3.0) - 1) * 0.001 : 0.0;
        if (gap + rounded >= 0) continue;  // no overlap left on the rounded box
        EXPECT_NEAR(deepest, gap + rounded, 1e-5) << (capsule ? "capsule" : "sphere") << " at the block's "
                                        << (where == Where::Face ? "face" : where == Where::FaceTilted ? "face, tilted" : where == Where::Edge ? "edge" : "corner")
                                        << ", overlap " << -gap;
      }
}

TEST_P(Physics, FallsFreelyUnderGravity) {
  Scene s;
  s.bodies.push_back(falling_box(Vec3(0, 0, 10)));
  auto world = make_world(s, GetParam());
  world->step(250);  // 0.5 s
  const double z = world->frame_pose(FrameRef::of_body(0)).position.z();
  EXPECT_NEAR(z, 10 - 0.5 * 9.81 * 0.25, 0.01);
  EXPECT_NEAR(world->time(), 0.5, 1e-12);
}

// Time from one upward zero crossing of the hinge angle to the next: one period.
double swing_period(World& world, int max_steps) {
  world.set_joint_state(0, 1, 0.05, 0);
  double previous = world.joint_position(0, 1), last_up = -1;
  for (int i = 0; i < max_steps; ++i) {
    world.step(1);
    const double q = world.joint_position(0, 1);
    if (previous < 0 && q >= 0) {
      if (last_up >= 0) return world.time() - last_up;
      last_up = world.time();
    }
    previous = q;
  }
  return -1;
}

TEST_P(Physics, PendulumSwingsWithTheSmallAnglePeriod) {
  // A point-like bob: T = 2 pi sqrt(I / (m g l)).
  auto world = make_world(pendulum_scene(0.0, 0.0), GetParam());
  EXPECT_NEAR(swing_period(*world, 4000), 2 * M_PI * std::sqrt((0.25 + 1e-4) / (9.81 * 0.5)), 0.005);
  // The bob hangs below the hinge along the link frame's -z.
  const Pose link = world->frame_pose(FrameRef::of_link(0, 1));
  EXPECT_NEAR((link.position - Vec3(0, 0, 2)).norm(), 0.0, resolution());
}

TEST_P(Physics, ArmatureSlowsTheSwingAsRotorInertia) {
  // With armature a: T = 2 pi sqrt((I + a) / (m g l)), a added in joint space; the hinge frame
  // turned so its axis lies along no axis of the parent.
  auto world = make_world(pendulum_scene(0.25, 0.3), GetParam());
  EXPECT_NEAR(swing_period(*world, 6000), 2 * M_PI * std::sqrt((0.25 + 1e-4 + 0.25) / (9.81 * 0.5)), 0.01);
}

TEST_P(Physics, ArmatureLoadsOnlyItsOwnJointAndDampingIsImplicit) {
  // Two hinges about z in a straight chain along x, no gravity, each with armature a (MuJoCo's
  // dof_armature: M's diagonal only; the Shadow hand's fingers are such chains, with a ~10x the
  // links' inertia) and damping k. A servo torque t on the first joint alone, from rest: after one
  // step of MuJoCo's Euler (damping implicit) v = dt (M + dt k)^-1 (t, 0), with M11 = I1 + m1 c1^2
  // + I2 + m2 (l1 + c2)^2 + a, M12 = I2 + m2 (c2^2 + l1 c2), M22 = I2 + m2 c2^2 + a. Armature as
  // link inertia would add a to M11 and M12 too, and the second joint would turn back by almost
  // the first's angle instead of by 8% of it; explicit damping would leave out dt k (a 17% faster
  // first joint here).
  const double m = 0.1, a = 0.01, l = 0.1, c = 0.05, k = 1.0;
  const Vec3 half(0.05, 0.01, 0.01);  // hinge_chain_scene's links
  Scene s = hinge_chain_scene(m);
  s.timestep = 0.002;
  for (int i = 1; i <= 2; ++i) {
    s.articulations[0].links[i].joint.armature = a;
    s.articulations[0].links[i].joint.damping = k;
  }
  const PositionServo& servo = s.servos[0];
  auto world = make_world(s, GetParam());
  const double torque = 0.5;
  world->set_servo_control(0, torque / servo.kp);  // kp (u - q) at q = 0
  world->step(1);
  const double inertia = m / 12 * (4 * half.x() * half.x() + 4 * half.y() * half.y());  // about z
  const double m11 = inertia + m * c * c + inertia + m * (l + c) * (l + c) + a + s.timestep * k;
  const double m12 = inertia + m * (c * c + l * c);
  const double m22 = inertia + m * c * c + a + s.timestep * k;
  const double det = m11 * m22 - m12 * m12;
  const double v1 = s.timestep * torque * m22 / det, v2 = -s.timestep * torque * m12 / det;
  const double tolerance = GetParam() == "bullet-f32" ? 1e-4 : 1e-7;  // relative
  EXPECT_NEAR(world->joint_velocity(0, 1), v1, tolerance * std::abs(v1));
  EXPECT_NEAR(world->joint_velocity(0, 2), v2, tolerance * std::abs(v1));
}

TEST_P(Physics, FramePosesFollowJointAngles) {
  auto world = make_world(drop_scene(), GetParam());
  world->set_joint_state(0, 1, M_PI / 2, 0);  // shoulder about +y: x goes to -z
  world->set_joint_state(0, 2, 0.05, 0);
  const Pose slider = world->frame_pose(FrameRef::of_link(0, 2));
  EXPECT_NEAR((slider.position - Vec3(0.5, 0.5, 1.0) - Vec3(0, 0, -0.55)).norm(), 0.0, resolution());
  EXPECT_NEAR(world->joint_position(0, 2), 0.05, resolution());
}

TEST_P(Physics, SaveStepRestoreStepIsBitExact) {
  auto world = make_world(drop_scene(), GetParam());
  world->set_joint_state(0, 1, 0.3, 0.5);
  world->step(40);  // the box is in the air, the arm swinging
  const State saved = world->save();
  std::vector<State> first;
  for (int i = 0; i < 20; ++i) {
    world->step(20);
    first.push_back(world->save());
  }
  world->restore(saved);
  for (int i = 0; i < 20; ++i) {
    world->step(20);
    const State again = world->save();
    ASSERT_EQ(again.values, first[i].values) << "diverged after " << i + 1 << " steps";
    ASSERT_EQ(again.time, first[i].time);
  }
}

// As a task uses a world: writes between steps (a finger reset each step, a moved weld target),
// with the box resting on the floor so that the contact solver's warm start matters.
TEST_P(Physics, SaveRestoreIsBitExactWithWritesBetweenSteps) {
  Scene s = drop_scene();
  TargetWeld weld;
  weld.link = 2;
  weld.initial_target.position = Vec3(0.5, 0.5, 0.5);
  s.welds.push_back(weld);
  auto world = make_world(s, GetParam());
  auto advance = [&](int i) {
    world->set_weld_target(0, Pose{Vec3(0.5 + 0.01 * i, 0.5, 0.5), Quat(1, 0.01 * i, 0, 0)});
    world->step(20);
    world->set_joint_state(0, 2, 0.0, world->joint_velocity(0, 2));
  };
  for (int i = 0; i < 15; ++i) advance(i);  // the box lands
  const State saved = world->save();
  std::vector<State> first;
  for (int i = 0; i < 10; ++i) {
    advance(i);
    first.push_back(world->save());
  }
  world->restore(saved);
  for (int i = 0; i < 10; ++i) {
    advance(i);
    ASSERT_EQ(world->save().values, first[i].values) << "diverged after " << i + 1 << " steps";
  }
}

// Env::step saves into one State every step to check for divergence: save_into must overwrite
// whatever the State held (here: a longer state of junk and another time) and reuse its storage.
TEST_P(Physics, SaveIntoOverwritesAUsedStateWithoutReallocating) {
  auto world = make_world(drop_scene(), GetParam());
  world->set_joint_state(0, 1, 0.3, 0.5);
  world->step(40);
  State used;
  used.time = 99.0;
  used.values.assign(10 * world->save().values.size(), 7.0);
  const double* storage = used.values.data();
  world->save_into(used);
  EXPECT_EQ(used.values.data(), storage) << "save_into reallocated a State that had room";
  EXPECT_EQ(used.time, world->time());
  std::vector<State> first;
  for (int i = 0; i < 5; ++i) {
    world->step(20);
    first.push_back(world->save());
  }
  world->restore(used);  // refuses a state of the wrong size, so the junk must be gone
  for (int i = 0; i < 5; ++i) {
    world->step(20);
    world->save_into(used);
    ASSERT_EQ(used.values, first[i].values) << "diverged after " << i + 1 << " steps";
  }
}

TEST_P(Physics, TwoWorldsOfOneSceneStepIdentically) {
  auto a = make_world(drop_scene(), GetParam());
  auto b = make_world(drop_scene(), GetParam());
  for (int i = 0; i < 30; ++i) {
    a->step(20);
    b->step(20);
  }
  EXPECT_EQ(a->save().values, b->save().values);
}

TEST_P(Physics, RestoreRefusesAStateOfAnotherScene) {
  auto world = make_world(drop_scene(), GetParam());
  State wrong = world->save();
  wrong.values.pop_back();
  EXPECT_THROW(world->restore(wrong), std::invalid_argument);
}

// A single link on a slide with no gravity, pulled by a weld: the error follows the critically
// damped response e(t) = e0 (1 + t / tc) exp(-t / tc) of solref (tc, 1).
TEST_P(Physics, WeldPullsLikeACriticallyDampedSpring) {
  Scene s = slider_scene(3.0);
  TargetWeld weld;
  weld.link = 1;
  weld.softness.time_constant = 0.02;
  s.welds.push_back(weld);
  auto world = make_world(s, GetParam());
  world->set_weld_target(0, Pose{Vec3(0.1, 0, 0), Quat::Identity()});
  const double tc = 0.02, t = 0.04;
  world->step(static_cast<int>(std::round(t / s.timestep)));
  const double expected_error = 0.1 * (1 + t / tc) * std::exp(-t / tc);
  const double error = 0.1 - world->joint_position(0, 1);
  // Discrete steps and the impedance's regularisation: within 15% of the continuous response.
  EXPECT_NEAR(error, expected_error, 0.15 * expected_error);
  world->step(500);
  EXPECT_NEAR(world->joint_position(0, 1), 0.1, 1e-4);
}

// A free-floating articulation welded through an offset frame: the offset frame, not the link
// origin, is pulled onto the target (MuJoCo: relpose = the inverse of the offset).
TEST_P(Physics, WeldPullsTheOffsetFrameOntoTheTarget) {
  Scene s;
  s.gravity = Vec3::Zero();
  Articulation a;
  a.name = "hand";
  a.fixed_base = false;
  a.base_pose.position = Vec3(0, 0, 1);
  Link palm;
  palm.name = "palm";
  palm.inertial = solid_box(1.0, Vec3(0.05, 0.03, 0.02));
  palm.collision.push_back(box(Vec3(0.05, 0.03, 0.02)));
  a.links.push_back(palm);
  s.articulations.push_back(a);
  TargetWeld weld;
  weld.name = "grip";
  weld.link_offset = Pose{Vec3(0.2, 0, -0.1), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))};
  weld.initial_target = a.base_pose * weld.link_offset;  // satisfied at the start
  s.welds.push_back(weld);
  auto world = make_world(s, GetParam());
  world->step(50);
  EXPECT_NEAR((world->frame_pose(FrameRef::of_link(0, 0)).position - Vec3(0, 0, 1)).norm(), 0, 100 * resolution());
  const Pose target{Vec3(0.3, -0.2, 1.2), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()))};
  world->set_weld_target(0, target);
  world->step(1000);
  const Pose link = world->frame_pose(FrameRef::of_link(0, 0));
  const Pose welded = link * weld.link_offset;
  EXPECT_NEAR((welded.position - target.position).norm(), 0, convergence());
  EXPECT_NEAR(welded.orientation.angularDistance(target.orientation), 0, convergence());
  EXPECT_GT((link.position - target.position).norm(), 0.1);  // the link origin sits off the target
}

// A floating-base tree is outside the factorised-tree path of the Bullet backend (Bullet's own
// passes serve it): dropped on the floor beside a fixed arm, it lands and rests there.
TEST_P(Physics, AFloatingArticulationComesToRestOnTheFloor) {
  Scene s = drop_scene();
  Articulation a;
  a.name = "free";
  a.fixed_base = false;
  a.base_pose.position = Vec3(-0.5, 0, 0.2);
  Link base = root_link();
  base.inertial = solid_box(1.0, Vec3(0.1, 0.05, 0.02));
  base.collision.push_back(box(Vec3(0.1, 0.05, 0.02)));
  a.links.push_back(base);
  a.links.push_back(box_link("flap", 0, JointType::Revolute, Vec3::UnitY(), Vec3(0.15, 0, 0), 0.2, Vec3(0.05, 0.05, 0.02)));
  s.articulations.push_back(a);
  auto world = make_world(s, GetParam());
  for (int i = 0; i < 20; ++i) world->step(50);  // 2 s
  const double z = world->frame_pose(FrameRef::of_link(1, 0)).position.z();
  EXPECT_GT(z, 0.015);  // on the floor, not through it
  EXPECT_LT(z, 0.03);
  EXPECT_LT(world->frame_velocity(FrameRef::of_link(1, 0)).linear.norm(), 1e-2);
}

TEST_P(Physics, JointDampingDecaysVelocityAtTheRateItSets) {
  auto world = make_world(slider_scene(1.0, 20.0, 1.0), GetParam());
  world->set_joint_state(0, 1, 0, 1.0);
  world->step(100);  // 0.2 s: exp(-c t / (m + a)) = exp(-2)
  EXPECT_NEAR(world->joint_velocity(0, 1), std::exp(-2.0), 0.01);
}

TEST_P(Physics, FreeBodyDampingIsImplicitPerPrincipalAxis) {
  // A free body's damping c as MuJoCo's free joint damping="c" under its Euler integrator (damping
  // implicit, as the test above): each step v' = m / (m + dt c) (v + dt g) and, about a principal
  // axis k, w' = I_k / (I_k + dt c) w. The Shadow hand's objects have c = 0.01 on inertias of
  // 1e-6..1e-4 kg m^2 (the pen's axial 1.4e-6), so dt c / I_k is 0.2..15: per axis, not as a mean,
  // and not as exp(-c / I) per second, which is 1 - 1e-58 and rounds to a full stop each step.
  const double mass = 0.05, c = 0.01;
  const Vec3 half(0.04, 0.02, 0.01);  // principal moments 8.3e-6, 2.8e-5, 3.3e-5 kg m^2
  const Inertial inertial = solid_box(mass, half);
  const Pose turned{Vec3(0, 0, 1), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()))};
  const Vec3 v0(0.3, -0.2, 0.1);
  const double tolerance = GetParam() == "bullet-f32" ? 1e-5 : 1e-9;  // relative
  for (int axis = 0; axis < 3; ++axis) {
    Scene s;
    s.timestep = 0.002;
    Body b;
    b.name = "bar";
    b.pose = turned;
    b.inertial = inertial;
    b.collision.push_back(box(half));
    b.linear_damping = b.angular_damping = c;
    s.bodies.push_back(b);
    auto world = make_world(s, GetParam());
    const Vec3 w0 = turned.orientation * Vec3::Unit(axis) * 2.0;  // about a principal axis: no gyroscopic torque
    world->set_body_state(0, turned, {v0, w0});
    const double keep_linear = mass / (mass + s.timestep * c);
    const double moment = inertial.inertia(axis, axis);
    const double keep_angular = moment / (moment + s.timestep * c);
    Vec3 v = v0;
    for (int step = 1; step <= 10; ++step) {
      world->step(1);
      v = keep_linear * (v + s.timestep * s.gravity);
      const Twist twist = world->frame_velocity(FrameRef::of_body(0));
      const Vec3 w = w0 * std::pow(keep_angular, step);
      EXPECT_NEAR((twist.angular - w).norm(), 0.0, tolerance * w0.norm()) << "axis " << axis << ", step " << step;
      EXPECT_NEAR((twist.linear - v).norm(), 0.0, tolerance * v0.norm()) << "axis " << axis << ", step " << step;
    }
  }
}

// MuJoCo's soft contact at rest (engine_core_constraint.c; docs/backends.md): each row's force
// solves (A + R) f = aref - a0 with aref = -K d r, R = (1 - d) / d times the row's diagApprox, which
// for a free body is 1/m (its invweight0), and, for the pyramid of friction 1 (2 x 2 edges of
// R_py = 4 (1 - d) / d / m), an effective (1 - d) / d / m on the normal. At rest a0 = -g and f
// carries the weight shared by the n contacts, so the depth solves |r| = g (1 - d) / (n d^2 K),
// d = d(|r|) on solimp's curve: the same at every mass. Bullet's own rows (a constant CFM) sank
// 0.0005 mm at 0.05 kg and 0.09 mm at 2 kg.
double mujoco_resting_depth(const ContactSoftness& c, int contacts) {
  const double K = 1 / (c.impedance_max * c.impedance_max * c.time_constant * c.time_constant * c.damping_ratio *
                        c.damping_ratio);
  double depth = 0;
  for (int i = 0; i < 200; ++i) {  // fixed point: d rises slowly with the depth
    const double x = std::min(1.0, depth / c.width);
    const double y = x <= c.midpoint ? std::pow(x, c.power) / std::pow(c.midpoint, c.power - 1)
                                     : 1 - std::pow(1 - x, c.power) / std::pow(1 - c.midpoint, c.power - 1);
    const double d = c.impedance_min + y * (c.impedance_max - c.impedance_min);
    depth = 9.81 * (1 - d) / (contacts * d * d * K);
  }
  return depth;
}

TEST_P(Physics, ContactDepthUnderLoadIsMuJoCosSoftConstraintAtEveryMass) {
  const double box_depth = mujoco_resting_depth(ContactSoftness{}, 4);     // 0.108 mm on its 4 corners
  const double sphere_depth = mujoco_resting_depth(ContactSoftness{}, 1);  // 0.367 mm on its one point
  for (const double mass : {0.05, 0.15, 2.0}) {
    Scene s;
    s.bodies.push_back(floor_body());
    Body cube = free_box("box", Vec3(0, 0, 0.025), 0.025);
    cube.inertial = solid_box(mass, Vec3::Constant(0.025));
    s.bodies.push_back(cube);
    Body ball;
    ball.name = "ball";
    ball.pose.position = Vec3(0.3, 0, 0.03);
    ball.inertial.mass = mass;
    ball.inertial.inertia = Mat3::Identity() * (0.4 * mass * 0.03 * 0.03);
    Shape sphere;
    sphere.type = ShapeType::Sphere;
    sphere.size = Vec3(0.03, 0, 0);
    ball.collision.push_back(sphere);
    s.bodies.push_back(ball);
    auto world = make_world(s, GetParam());
    world->step(500);  // 1 s
    EXPECT_NEAR(0.025 - world->frame_pose(FrameRef::of_body(1)).position.z(), box_depth, 0.03 * box_depth)
        << "box of " << mass << " kg";
    EXPECT_NEAR(0.03 - world->frame_pose(FrameRef::of_body(2)).position.z(), sphere_depth, 0.03 * sphere_depth)
        << "sphere of " << mass << " kg";
  }
}

// Under a tangential load below mu N a soft contact does not stick: MuJoCo's pyramid edges are
// regularised and damped towards no slip, so a box on a slope creeps at a steady speed (the Fetch
// gripper creeping on the table), 2 mm/s at a slope of 0.4, where the uphill corners carry so
// little of the weight that their edges' split is bounded (rows on the normal and tangent axes,
// the regularisers' split at rest, creep 11% slower there). The reference is libmujoco on the
// same scene.
double creep_speed(const std::string& backend, double mass) {
  Scene s;
  const double slope = 0.4;  // tan: well inside the friction cone
  s.gravity = Vec3(slope, 0, -1).normalized() * 9.81;
  s.bodies.push_back(floor_body());
  Body cube = free_box("box", Vec3(0, 0, 0.025), 0.025);
  cube.inertial = solid_box(mass, Vec3::Constant(0.025));
  s.bodies.push_back(cube);
  auto world = make_world(s, backend);
  world->step(250);
  const double x0 = world->frame_pose(FrameRef::of_body(1)).position.x();
  world->step(500);
  return (world->frame_pose(FrameRef::of_body(1)).position.x() - x0) / 1.0;
}

TEST_P(Physics, ContactCreepsUnderATangentialLoadAsMuJoCos) {
  for (const double mass : {0.05, 2.0}) {
    const double reference = creep_speed("mujoco", mass);
    ASSERT_GT(reference, 1e-4) << "MuJoCo's soft friction creeps";
    EXPECT_NEAR(creep_speed(GetParam(), mass), reference, 0.03 * reference) << mass << " kg";
  }
}

TEST_P(Physics, StiffDampingOnALightLinkStaysStable) {
  // 1000 N·s/m on 10 g would explode if applied explicitly (c dt / m = 200).
  Scene s;
  Articulation a = arm();
  a.links[2].joint.damping = 1000;
  a.links[2].inertial = solid_box(0.01, Vec3::Constant(0.01));
  s.articulations.push_back(a);
  auto world = make_world(s, GetParam());
  world->set_joint_state(0, 2, 0, 2.0);
  world->step(100);
  EXPECT_LT(std::abs(world->joint_velocity(0, 2)), 1e-3);
  EXPECT_TRUE(std::isfinite(world->joint_position(0, 2)));
}

TEST_P(Physics, PositionServoHoldsItsTargetAgainstGravity) {
  Scene s = drop_scene();
  PositionServo servo;
  servo.name = "shoulder";
  servo.link = 1;
  servo.kp = 2000;
  servo.kv = 50;
  s.servos.push_back(servo);
  auto world = make_world(s, GetParam());
  world->set_servo_control(0, -0.5);
  world->step(1000);
  // Static error of a P servo is the gravity torque over kp: m g l cos(q) / kp.
  const double q = world->joint_position(0, 1);
  EXPECT_NEAR(q, -0.5, 0.02);
}

TEST_P(Physics, JointLimitsHold) {
  auto world = make_world(drop_scene(), GetParam());
  world->set_joint_state(0, 1, M_PI / 2, 0);  // slide axis along gravity
  world->step(500);
  EXPECT_LT(world->joint_position(0, 2), 0.1 + 5e-3);
  EXPECT_GT(world->joint_position(0, 2), 0.09);
}

// Where the scene's one joint is after 1 s with dry friction `friction` on it, pushed by a servo
// whose force saturates at `push`.
double travel_under_push(Scene s, const std::string& backend, double friction, double push) {
  s.articulations[0].links[1].joint.friction_loss = friction;
  PositionServo servo;
  servo.name = "push";
  servo.link = 1;
  servo.kp = 1e4;
  servo.force_range = std::array<double, 2>{-push, push};
  s.servos.push_back(servo);
  auto world = make_world(s, backend);
  world->set_servo_control(0, 10.0);
  world->step(static_cast<int>(std::lround(1.0 / s.timestep)));
  return world->joint_position(0, 1);
}

TEST_P(Physics, FrictionLossHoldsAgainstASmallerForceAndYieldsToALarger) {
  // A 1 kg cart, 1 N of friction. MuJoCo's friction loss is soft: it creeps ~0.5 mm, where without
  // friction the cart would go 0.25 m.
  EXPECT_LT(std::abs(travel_under_push(slider_scene(1.0), GetParam(), 1.0, 0.5)), 1e-3);
  // 2 N against 1 N of friction: 1 m/s^2 for 1 s travels 0.5 m.
  EXPECT_NEAR(travel_under_push(slider_scene(1.0), GetParam(), 1.0, 2.0), 0.5, 0.01);
}

TEST_P(Physics, FrictionLossOnAHingeWithArmatureHoldsAndYieldsAlike) {
  // The same on a hinge with armature (Bullet applies that friction as a bounded torque): the 1 kg
  // bob 0.5 m out, 0.05 N·m of friction, no gravity.
  Scene hinge = pendulum_scene(0.01, 0.0);
  hinge.gravity = Vec3::Zero();
  EXPECT_LT(std::abs(travel_under_push(hinge, GetParam(), 0.05, 0.025)), 1e-3);
  // 0.05 N·m net on 0.25 + 1e-4 + 0.01 kg m^2 for 1 s: 0.0961 rad.
  EXPECT_NEAR(travel_under_push(hinge, GetParam(), 0.05, 0.1), 0.0961, 0.003);
}

TEST_P(Physics, FixedTendonCouplesAnUndrivenJointWithinItsRange) {
  // Two hinges about z in a chain, no gravity; a servo turns the first to 0.5 rad and a tendon
  // q1 - q2 in [-0.01, 0.01] must bring the undriven second along.
  Scene s = hinge_chain_scene(0.05);
  s.servos[0].kv = 0.2;
  auto coupled = s;
  coupled.tendons.push_back({"coupling", 0, {{1, 1.0}, {2, -1.0}}, {-0.01, 0.01}, Softness{}});
  auto free_world = make_world(s, GetParam());
  auto coupled_world = make_world(coupled, GetParam());
  for (World* w : {free_world.get(), coupled_world.get()}) {
    w->set_servo_control(0, 0.5);
    w->step(2000);
  }
  EXPECT_NEAR(coupled_world->joint_position(0, 1), 0.5, 0.02);
  EXPECT_LT(std::abs(coupled_world->joint_position(0, 1) - coupled_world->joint_position(0, 2)), 0.015);
  // Without the tendon the second hinge is left behind (it swings back as the first turns).
  EXPECT_GT(std::abs(free_world->joint_position(0, 1) - free_world->joint_position(0, 2)), 0.1);
}

// A block on two slides of one articulation (x, then y), pressed by 10 N along -x against the
// fixed root's box and pulled by 2 N along y, for 0.5 s without gravity. Returns (x, y).
std::pair<double, double> pressed_block(const std::string& backend, std::optional<bool> pair_frictionless) {
  Scene s;
  s.gravity = Vec3::Zero();
  Articulation a;
  a.name = "jig";
  a.links.push_back(root_link());
  a.links[0].collision.push_back(box(Vec3(0.05, 0.5, 0.05)));
  for (int i = 1; i <= 2; ++i) {
    Link l;
    l.name = i == 1 ? "carriage" : "block";
    l.parent = i - 1;
    l.joint.name = i == 1 ? "x" : "y";
    l.joint.type = JointType::Prismatic;
    l.joint.axis = i == 1 ? Vec3::UnitX() : Vec3::UnitY();
    if (i == 1) l.joint.origin.position = Vec3(0.2, 0, 0);
    l.inertial = solid_box(1.0, Vec3::Constant(0.05));
    if (i == 2) l.collision.push_back(box(Vec3::Constant(0.05)));
    a.links.push_back(l);
  }
  s.articulations.push_back(a);
  for (int i = 1; i <= 2; ++i) {
    PositionServo servo;
    servo.name = a.links[i].joint.name;
    servo.link = i;
    servo.kp = 1e4;
    const double force = i == 1 ? 10.0 : 2.0;
    servo.force_range = std::array<double, 2>{-force, force};
    s.servos.push_back(servo);
  }
  if (pair_frictionless) s.collision_pairs.push_back({0, 0, 2, *pair_frictionless});
  auto world = make_world(s, backend);
  world->set_servo_control(0, -1.0);
  world->set_servo_control(1, 1.0);
  world->step(250);
  return {world->joint_position(0, 1), world->joint_position(0, 2)};
}

// A 10 kg plunger on a vertical slide, pressed by 1000 N into a static slab for 1 s without
// gravity, both with the given contact softness. Returns how deep it sinks (m).
double pressed_depth(const std::string& backend, const ContactSoftness& softness) {
  Scene s;
  s.gravity = Vec3::Zero();
  Body slab;
  slab.name = "slab";
  slab.is_static = true;
  slab.pose.position = Vec3(0, 0, -0.05);
  slab.collision.push_back(box(Vec3(0.5, 0.5, 0.05)));
  slab.collision.back().material.softness = softness;
  s.bodies.push_back(slab);
  Articulation a;
  a.name = "press";
  a.links.push_back(root_link());
  // At q = 0 its face touches the slab.
  Link plunger = box_link("plunger", 0, JointType::Prismatic, Vec3::UnitZ(), Vec3(0, 0, 0.05), 10.0, Vec3::Constant(0.05));
  plunger.collision.back().material.softness = softness;
  a.links.push_back(plunger);
  s.articulations.push_back(a);
  s.servos.push_back({.name = "plunger", .link = 1, .kp = 1e6, .force_range = std::array<double, 2>{-1000.0, 1000.0}});
  auto world = make_world(s, backend);
  world->set_servo_control(0, -0.5);
  world->step(500);
  return -world->joint_position(0, 1);
}

// The scene's materials say how soft their contacts are (MuJoCo's solref / solimp), and every
// backend honours them: a softer pair lets a pressed part sink much deeper. (How deep differs
// between the engines: MuJoCo's regulariser scales with the inverse inertia, Bullet's CFM does not.)
TEST_P(Physics, PressedPartSinksDeeperIntoASofterSurface) {
  const double firm = pressed_depth(GetParam(), ContactSoftness{});
  const double soft = pressed_depth(GetParam(), ContactSoftness{0.04, 1.0, 0.8, 0.8, 0.001});
  EXPECT_GT(firm, 0.0);
  EXPECT_GT(soft, 3 * firm) << "firm " << firm << " soft " << soft;
  EXPECT_LT(soft, 0.05);  // it still holds
}

// One Bullet collision object has one softness, so Bullet refuses a part whose shapes differ in it,
// naming the part; MuJoCo gives each geom its own.
TEST_P(Physics, ShapesOfDifferentSoftnessInOnePartAreRefusedByBullet) {
  Scene s = drop_scene();
  Body& box_body = s.bodies[1];
  box_body.collision.push_back(box_body.collision[0]);
  box_body.collision[1].local.position = Vec3(0.05, 0, 0);
  box_body.collision[1].material.softness.time_constant = 0.05;
  if (GetParam() == "mujoco") {
    EXPECT_NO_THROW(make_world(s, GetParam()));
    return;
  }
  try {
    make_world(s, GetParam());
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("body '" + box_body.name + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("contact softness"), std::string::npos) << what;
  }
}

TEST_P(Physics, CollisionPairsMakeLinksOfOneArticulationCollide) {
  // Unpaired, the block passes through the root (10 N on 2 kg for 0.5 s: 0.625 m).
  EXPECT_LT(pressed_block(GetParam(), std::nullopt).first, -0.3);
  // Paired: it stops at the root's face (x = -0.1), and friction (1 x 10 N) holds it against 2 N
  // (MuJoCo's soft friction lets it creep a few cm).
  const auto [x, y] = pressed_block(GetParam(), false);
  EXPECT_NEAR(x, -0.1, 2e-3);
  EXPECT_LT(std::abs(y), 0.05);
  // Frictionless (MuJoCo's condim 1): 2 N on 1 kg for 0.5 s slides it 0.25 m.
  const auto [fx, fy] = pressed_block(GetParam(), true);
  EXPECT_NEAR(fx, -0.1, 2e-3);
  EXPECT_NEAR(fy, 0.25, 0.03);
}

TEST_P(Physics, BadScenesAreRefusedWithTheElementNamed) {
  Scene s = drop_scene();
  s.bodies[1].inertial.mass = -1;
  try {
    make_world(s, GetParam());
    FAIL() << "accepted a negative mass";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("body 'box'"), std::string::npos) << e.what();
  }
  Scene tendon = drop_scene();
  tendon.tendons.push_back({"loose", 0, {{1, 1.0}}, {0.1, -0.1}, Softness{}});
  try {
    make_world(tendon, GetParam());
    FAIL() << "accepted a tendon range with lower > upper";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tendon 'loose'"), std::string::npos) << e.what();
  }
  Scene pair = drop_scene();
  pair.collision_pairs.push_back({0, 2, 2, false});
  try {
    make_world(pair, GetParam());
    FAIL() << "accepted a link paired with itself";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collision pair 'slider'-'slider'"), std::string::npos) << e.what();
  }
  Scene soft = drop_scene();
  soft.bodies[1].collision[0].material.softness.impedance_max = 1.5;
  try {
    make_world(soft, GetParam());
    FAIL() << "accepted an impedance above 1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("body 'box'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("impedances must lie in (0, 1)"), std::string::npos) << e.what();
  }
  Scene t = drop_scene();
  t.articulations[0].links[2].parent = 5;
  EXPECT_THROW(make_world(t, GetParam()), std::invalid_argument);
  try {
    make_world(drop_scene(), "havok");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("havok"), std::string::npos);
  }
}

}  // namespace
}  // namespace goalbench::physics
