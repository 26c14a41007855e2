// CollisionWorld: point containment and shape overlap against static geometry.
#include "goalbench/physics/collision.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace goalbench::physics {
namespace {

Shape shape(ShapeType type, const Vec3& size, const Pose& local = {}) {
  Shape s;
  s.type = type;
  s.size = size;
  s.local = local;
  return s;
}

Body static_body(const std::string& name, const Pose& pose, std::vector<Shape> shapes) {
  Body b;
  b.name = name;
  b.is_static = true;
  b.pose = pose;
  b.collision = std::move(shapes);
  return b;
}

// Body 0: a box of half extents (0.5, 0.25, 0.1) at (1, 0, 0), rotated 90 degrees about z, so it
// spans x in [0.75, 1.25], y in [-0.5, 0.5]. Body 1: a sphere of radius 0.2 at (-1, 0, 0) and a
// capsule (r 0.1, half length 0.3 along z) at (0, 2, 0). Body 2 moves: ignored.
Scene test_scene() {
  Scene scene;
  scene.bodies.push_back(static_body("box", {Vec3(1, 0, 0), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))},
                                     {shape(ShapeType::Box, Vec3(0.5, 0.25, 0.1))}));
  scene.bodies.push_back(static_body("round", {Vec3(-1, 0, 0), Quat::Identity()},
                                     {shape(ShapeType::Sphere, Vec3(0.2, 0, 0)),
                                      shape(ShapeType::Capsule, Vec3(0.1, 0.3, 0), {Vec3(1, 2, 0), Quat::Identity()})}));
  Body moving = static_body("moving", {Vec3(0, 0, 0), Quat::Identity()}, {shape(ShapeType::Box, Vec3(1, 1, 1))});
  moving.is_static = false;
  moving.inertial.mass = 1;
  moving.inertial.inertia = Mat3::Identity();
  scene.bodies.push_back(moving);
  return scene;
}

TEST(CollisionWorld, PointsInsideAndOutsideARotatedBox) {
  const CollisionWorld world(test_scene());
  EXPECT_EQ(world.size(), 3);  // the moving body is not part of it
  EXPECT_EQ(world.body_containing(Vec3(1, 0, 0)), 0);
  EXPECT_EQ(world.body_containing(Vec3(1.2, 0.45, 0.05)), 0);
  EXPECT_EQ(world.body_containing(Vec3(1.3, 0, 0)), -1);   // x beyond 1.25: the rotation counts
  EXPECT_EQ(world.body_containing(Vec3(1, 0.55, 0)), -1);
  EXPECT_EQ(world.body_containing(Vec3(1, 0, 0.11)), -1);
  EXPECT_EQ(world.body_containing(Vec3(0, 0, 0)), -1);      // inside the moving body only
  // Just either side of a face.
  EXPECT_EQ(world.body_containing(Vec3(1.25 - 1e-12, 0, 0)), 0);
  EXPECT_EQ(world.body_containing(Vec3(1.25 + 1e-12, 0, 0)), -1);
}

TEST(CollisionWorld, PointsInSpheresAndCapsules) {
  const CollisionWorld world(test_scene());
  EXPECT_EQ(world.body_containing(Vec3(-1.15, 0.1, 0)), 1);
  EXPECT_EQ(world.body_containing(Vec3(-1.15, 0.15, 0)), -1);  // 0.212 from the centre
  EXPECT_EQ(world.body_containing(Vec3(0.05, 2, 0.35)), 1);     // inside the capsule's end cap
  EXPECT_EQ(world.body_containing(Vec3(0.05, 2, 0.39)), -1);    // 0.103 from the cap's centre
  EXPECT_EQ(world.body_containing(Vec3(0.15, 2, 0)), -1);
}

TEST(CollisionWorld, ProbesOverlapWhatTheyPenetrate) {
  const CollisionWorld world(test_scene());
  const Shape ball = shape(ShapeType::Sphere, Vec3(0.1, 0, 0));
  EXPECT_EQ(world.overlapping(ball, {Vec3(0.7, 0, 0), Quat::Identity()}), std::vector<int>{0});
  EXPECT_TRUE(world.overlapping(ball, {Vec3(0.6, 0, 0), Quat::Identity()}).empty());
  // A long box across both bodies.
  const Shape bar = shape(ShapeType::Box, Vec3(1.5, 0.05, 0.05));
  EXPECT_EQ(world.overlapping(bar, {Vec3(0, 0, 0), Quat::Identity()}), (std::vector<int>{0, 1}));
  // Turned 90 degrees, it misses both.
  EXPECT_TRUE(world.overlapping(bar, {Vec3(0, 0, 0), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))}).empty());
}

TEST(CollisionWorld, UnsupportedShapesAreRefusedClearly) {
  Scene scene;
  scene.bodies.push_back(static_body("floor", {}, {shape(ShapeType::Plane, Vec3(1, 1, 1))}));
  try {
    CollisionWorld world(scene);
    FAIL() << "accepted a plane";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("floor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("plane"), std::string::npos) << e.what();
  }
  const CollisionWorld world(test_scene());
  EXPECT_THROW(world.overlapping(shape(ShapeType::Box, Vec3(-1, 1, 1)), {}), std::invalid_argument);
}

// A grid of unit boxes tiles the plane: every point in it is in exactly the box of its cell.
TEST(CollisionWorld, AGridOfBoxesAnswersLikeTheGrid) {
  Scene scene;
  Body walls = static_body("walls", {}, {});
  const int n = 7;
  const double cell = 2.0 / n;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if ((r * 3 + c) % 4 == 0)
        walls.collision.push_back(shape(ShapeType::Box, Vec3(cell / 2, cell / 2, 0.1),
                                        {Vec3((r + 0.5) * cell - 1, (c + 0.5) * cell - 1, 0), Quat::Identity()}));
  scene.bodies.push_back(walls);
  const CollisionWorld world(scene);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(u(rng), u(rng), 0);
    const int r = std::clamp(static_cast<int>(std::floor((p.x() + 1) / 2 * n)), 0, n - 1);
    const int c = std::clamp(static_cast<int>(std::floor((p.y() + 1) / 2 * n)), 0, n - 1);
    ASSERT_EQ(world.contains(p), (r * 3 + c) % 4 == 0) << p.transpose();
  }
}

}  // namespace
}  // namespace goalbench::physics
