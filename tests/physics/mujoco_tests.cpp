// The MuJoCo backend's own behaviour: the MJCF it generates, what it refuses, how it maps the
// description's collision rules and weld offsets onto MuJoCo's.
#include "goalbench/physics/world.hpp"
#include "mjcf.hpp"
#include "scene_builders.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>

namespace goalbench::physics {
namespace {

using testing::box;
using testing::floor_body;
using testing::solid_box;

Body free_box(const std::string& name, const Vec3& position) { return testing::free_box(name, position, 0.05); }

// Fixed base with two sibling slider links whose boxes overlap at the base (siblings: MuJoCo's
// parent-child filter does not separate them, only the collision bits can).
Articulation twins(const std::string& name, const Vec3& base, bool self_collision) {
  Articulation a;
  a.name = name;
  a.base_pose.position = base;
  a.self_collision = self_collision;
  Link root;
  root.name = "root";
  a.links.push_back(root);
  for (const char* link_name : {"left", "right"}) {
    Link l;
    l.name = link_name;
    l.parent = 0;
    l.joint.name = std::string(link_name) + "_x";
    l.joint.type = JointType::Prismatic;
    l.joint.axis = Vec3::UnitX();
    l.inertial = solid_box(0.5, Vec3::Constant(0.05));
    l.collision.push_back(box(Vec3::Constant(0.05)));
    l.collision.back().name = "cube";
    a.links.push_back(l);
  }
  return a;
}

// Something of everything the compiler writes.
Scene mixed_scene() {
  Scene s;
  s.bodies.push_back(floor_body());
  s.bodies.push_back(free_box("box", Vec3(0, 0, 0.3)));
  Articulation a = twins("arm", Vec3(0.5, 0.5, 0.5), false);
  s.articulations.push_back(a);
  PositionServo servo;
  servo.name = "left";
  servo.link = 1;
  servo.kp = 100;
  servo.kv = 5;
  servo.force_range = std::array<double, 2>{-10, 10};
  s.servos.push_back(servo);
  TargetWeld weld;
  weld.name = "grip";
  weld.link = 2;
  weld.link_offset = Pose{Vec3(0.2, 0, -0.1), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))};
  s.welds.push_back(weld);
  s.contact_exclusions.push_back({FrameRef::of_body(1), FrameRef::of_link(0, 1)});
  s.contact_exclusions.push_back({FrameRef::of_body(0), FrameRef::of_link(0, 2)});
  // A massless fixed tip (a jointless child body in MuJoCo) with a capsule.
  Link tip;
  tip.name = "tip";
  tip.parent = 1;
  tip.joint.origin = Pose{Vec3(0, 0, 0.1), Quat(Eigen::AngleAxisd(0.5, Vec3::UnitX()))};
  Shape capsule;
  capsule.type = ShapeType::Capsule;
  capsule.size = Vec3(0.01, 0.03, 0);
  tip.collision.push_back(capsule);
  s.articulations[0].links.push_back(tip);
  // One body with every other kind of shape, a mesh among them (a unit cube, scaled).
  Body odd = free_box("odd", Vec3(1, 0, 0.5));
  auto mesh = std::make_shared<Mesh>();
  for (int i = 0; i < 8; ++i) mesh->vertices.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  mesh->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (ShapeType type : {ShapeType::Sphere, ShapeType::Cylinder, ShapeType::Ellipsoid, ShapeType::Mesh}) {
    Shape shape;
    shape.type = type;
    shape.size = Vec3(0.02, 0.03, 0.04);
    shape.mesh = mesh;
    shape.local.position = Vec3(0.1, 0, 0);
    odd.collision.push_back(shape);
  }
  odd.collision.push_back(odd.collision.back());  // the same mesh at the same scale: one asset
  odd.collision.back().local.position = Vec3(-0.1, 0, 0);
  s.bodies.push_back(odd);
  return s;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

std::unique_ptr<mjModel, ModelDeleter> load_text(const std::string& xml, std::string& error) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  EXPECT_EQ(mj_makeEmptyFileVFS(vfs.get(), "scene.xml", static_cast<int>(xml.size())), 0);
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "scene.xml")], xml.data(), xml.size());
  char buf[1024] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML("scene.xml", vfs.get(), buf, sizeof buf));
  mj_deleteVFS(vfs.get());
  error = buf;
  return m;
}

TEST(Mujoco, GeneratedMjcfLoadsAsWritten) {
  const Scene s = mixed_scene();
  const std::string xml = scene_to_mjcf(s);
  EXPECT_NE(xml.find("angle=\"radian\""), std::string::npos);
  EXPECT_NE(xml.find("relpose="), std::string::npos);
  std::string error;
  auto m = load_text(xml, error);
  ASSERT_TRUE(m) << error << "\n" << xml;
  EXPECT_EQ(m->nu, 1);
  EXPECT_EQ(m->neq, 1);
  EXPECT_EQ(m->nmocap, 1);
  EXPECT_EQ(m->njnt, 4);  // two free bodies and two slides; the fixed tip has none
  EXPECT_EQ(m->nexclude, 3);  // the floor's plane is in the world body: excluded from there too
  EXPECT_EQ(m->nmesh, 1);  // two shapes share it
  const int mesh_geom = m->ngeom - 1;
  EXPECT_EQ(m->geom_type[mesh_geom], mjGEOM_MESH);
  EXPECT_NEAR(m->geom_rbound[mesh_geom], 0.5 * Vec3(0.02, 0.03, 0.04).norm(), 1e-9);  // scaled cube
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "a0/left"), 0);
  // The weld's relpose is the inverse of the link offset (eq_data: anchor 3, relpose pos 3, quat 4).
  const Pose rel = s.welds[0].link_offset.inverse();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->eq_data[3 + i], rel.position[i], 1e-12);
  EXPECT_NEAR(std::abs(m->eq_data[6] * rel.orientation.w() + m->eq_data[7] * rel.orientation.x() +
                       m->eq_data[8] * rel.orientation.y() + m->eq_data[9] * rel.orientation.z()),
              1.0, 1e-12);
  // The actuator is MuJoCo's position servo.
  EXPECT_DOUBLE_EQ(m->actuator_gainprm[0], 100);
  EXPECT_DOUBLE_EQ(m->actuator_biasprm[1], -100);
  EXPECT_DOUBLE_EQ(m->actuator_biasprm[2], -5);
  EXPECT_EQ(m->actuator_forcelimited[0], 1);
  // The world is built from the same text.
  auto world = make_world(s, "mujoco");
  EXPECT_EQ(world->backend_name(), "mujoco");
  // A fixed link is welded to its parent at its joint origin.
  world->set_joint_state(0, 1, 0.05, 0);
  const Pose expected = world->frame_pose(FrameRef::of_link(0, 1)) * s.articulations[0].links[3].joint.origin;
  const Pose tip = world->frame_pose(FrameRef::of_link(0, 3));
  EXPECT_NEAR((tip.position - expected.position).norm(), 0, 1e-12);
  EXPECT_NEAR(tip.orientation.angularDistance(expected.orientation), 0, 1e-9);
  EXPECT_THROW(world->joint_position(0, 3), std::invalid_argument);
}

// Each geom carries its material's softness as solref / solimp, which MuJoCo mixes by the mean for
// the contacts it finds; an explicit pair, which MuJoCo does not mix, is written with the mean.
TEST(Mujoco, ContactSoftnessIsWrittenPerGeomAndMixedForPairs) {
  Scene s;
  s.articulations.push_back(twins("jig", Vec3::Zero(), false));
  auto& links = s.articulations[0].links;
  links[1].collision[0].material.softness = {0.01, 1.0, 0.99, 0.99, 0.01};
  links[2].collision[0].material.softness = {0.03, 0.5, 0.8, 0.9, 0.002};
  s.collision_pairs.push_back({0, 1, 2, false});
  std::string error;
  auto m = load_text(scene_to_mjcf(s), error);
  ASSERT_TRUE(m) << error;
  ASSERT_EQ(m->ngeom, 2);
  EXPECT_DOUBLE_EQ(m->geom_solref[0], 0.01);
  EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * 0 + 1], 0.99);
  EXPECT_DOUBLE_EQ(m->geom_solref[2 * 1 + 1], 0.5);
  EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * 1 + 2], 0.002);
  ASSERT_EQ(m->npair, 1);
  EXPECT_DOUBLE_EQ(m->pair_solref[0], 0.02);
  EXPECT_DOUBLE_EQ(m->pair_solref[1], 0.75);
  EXPECT_DOUBLE_EQ(m->pair_solimp[0], 0.895);
  EXPECT_DOUBLE_EQ(m->pair_solimp[1], 0.945);
  EXPECT_DOUBLE_EQ(m->pair_solimp[2], 0.006);
}

TEST(Mujoco, AnInitialJointPositionPosesTheLinkAsOnBullet) {
  Scene s = testing::pendulum_scene(0.0, 0.0);
  s.articulations[0].links[1].joint.initial_position = 0.7;
  const auto bullet = make_world(s, "bullet");
  const auto mujoco = make_world(s, "mujoco");
  const FrameRef bob = FrameRef::of_link(0, 1);
  EXPECT_DOUBLE_EQ(mujoco->joint_position(0, 1), 0.7);
  EXPECT_LT((mujoco->frame_pose(bob).orientation.coeffs() - bullet->frame_pose(bob).orientation.coeffs()).norm(), 1e-9);
  // The link is turned by 0.7 rad about y from its pose at q = 0.
  const Quat expected(Eigen::AngleAxisd(0.7, Vec3::UnitY()));
  EXPECT_LT(mujoco->frame_pose(bob).orientation.angularDistance(expected), 1e-9);
}

TEST(Mujoco, RestitutionIsRefusedWithTheShapeNamed) {
  Scene s;
  s.bodies.push_back(free_box("ball", Vec3(0, 0, 1)));
  s.bodies[0].collision[0].name = "shell";
  s.bodies[0].collision[0].material.restitution = 0.5;
  try {
    make_world(s, "mujoco");
    FAIL() << "accepted restitution";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "mujoco: body 'ball' shape 'shell': restitution is not supported by the mujoco backend "
                 "(MuJoCo contacts are soft)");
  }
}

TEST(Mujoco, OtherInexpressibleFeaturesAreRefused) {
  Scene s;
  s.bodies.push_back(free_box("puck", Vec3(0, 0, 1)));
  s.bodies[0].linear_damping = 1;
  s.bodies[0].angular_damping = 2;
  try {
    make_world(s, "mujoco");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mujoco: body 'puck'"), std::string::npos) << e.what();
  }
  Scene flat;
  flat.bodies.push_back(free_box("tile", Vec3(0, 0, 1)));
  auto square = std::make_shared<Mesh>();
  square->source = "square.stl";
  square->vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  flat.bodies[0].collision[0].type = ShapeType::Mesh;
  flat.bodies[0].collision[0].mesh = square;
  try {
    make_world(flat, "mujoco");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'square.stl' is flat"), std::string::npos) << e.what();
  }
  Scene t;
  t.articulations.push_back(twins("arm", Vec3::Zero(), true));
  t.articulations[0].links[1].inertial.mass = 0;
  try {
    make_world(t, "mujoco");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link 'left'"), std::string::npos) << e.what();
  }
}

int touching(const World& w, const FrameRef& a, const FrameRef& b) {
  int n = 0;
  for (const Contact& c : w.contacts())
    if ((c.a == a && c.b == b) || (c.a == b && c.b == a)) ++n;
  return n;
}

TEST(Mujoco, SelfCollisionBitsSeparateOnlyLinksOfOneArticulation) {
  // (ct1 & ca2) || (ct2 & ca1): the twins overlap each other, a free box and a second articulation.
  for (bool self : {false, true}) {
    Scene s;
    s.gravity = Vec3::Zero();
    s.articulations.push_back(twins("first", Vec3::Zero(), self));
    s.articulations.push_back(twins("second", Vec3(0.08, 0, 0), false));
    s.bodies.push_back(free_box("box", Vec3(0, 0.08, 0)));
    auto world = make_world(s, "mujoco");
    const FrameRef left = FrameRef::of_link(0, 1), right = FrameRef::of_link(0, 2);
    EXPECT_EQ(touching(*world, left, right) > 0, self) << "self_collision " << self;
    EXPECT_GT(touching(*world, left, FrameRef::of_body(0)), 0) << "a link and a free box touch";
    EXPECT_GT(touching(*world, left, FrameRef::of_link(1, 1)), 0) << "two articulations touch";
    EXPECT_EQ(touching(*world, FrameRef::of_link(1, 1), FrameRef::of_link(1, 2)), 0);
  }
}

TEST(Mujoco, ContactNormalPointsFromBTowardsA) {
  Scene s;
  s.bodies.push_back(floor_body());
  s.bodies.push_back(free_box("box", Vec3(0, 0, 0.049)));
  auto world = make_world(s, "mujoco");
  world->step(1);
  const auto contacts = world->contacts();
  ASSERT_EQ(contacts.size(), 4u);  // the four corners of the face
  for (const Contact& c : contacts) {
    const Vec3 a_above_b = c.a == FrameRef::of_body(1) ? Vec3(0, 0, 1) : Vec3(0, 0, -1);
    EXPECT_NEAR((c.normal_on_b - a_above_b).norm(), 0, 1e-9);
    EXPECT_LT(c.distance, 0);
    EXPECT_GT(c.normal_impulse, 0);
    // On b's surface: the floor's top, or the box's bottom face pressed distance below it.
    EXPECT_NEAR(c.position.z(), c.b == FrameRef::of_body(0) ? 0.0 : c.distance, 1e-9);
  }
}

TEST(Mujoco, FreeBodyStateRoundTripsThroughWorldFrameVelocities) {
  Scene s;
  s.gravity = Vec3::Zero();
  s.bodies.push_back(free_box("box", Vec3(0, 0, 1)));
  auto world = make_world(s, "mujoco");
  const Pose pose{Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(1.0, Vec3(0, 1, 1).normalized()))};
  const Twist v{Vec3(0.1, -0.2, 0.3), Vec3(0.5, 0.4, -0.3)};
  world->set_body_state(0, pose, v);
  const Twist read = world->frame_velocity(FrameRef::of_body(0));
  EXPECT_NEAR((read.linear - v.linear).norm(), 0, 1e-12);
  EXPECT_NEAR((read.angular - v.angular).norm(), 0, 1e-12);
  const Vec3 offset(0.1, 0, 0);
  const Twist at = world->frame_velocity(FrameRef::of_body(0), offset);
  EXPECT_NEAR((at.linear - (v.linear + v.angular.cross(pose.orientation * offset))).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace goalbench::physics
