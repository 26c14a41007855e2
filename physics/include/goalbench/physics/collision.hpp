// Collision queries on static geometry, outside any dynamics: "does this shape, at this pose,
// penetrate anything?" and "which shape contains this point?". For tasks whose rules are
// geometric rather than dynamic (the VDS mazes: a kinematic particle that stops dead at walls).
//
// It is always Bullet (float64) underneath, whatever backend steps the dynamics of the same scene,
// so a rule decided here is the same on every backend. Candidates come from Bullet's broadphase
// (a dynamic AABB tree); the narrowphase is Bullet's: btBoxShape::isInside and exact local-frame
// tests for points, GJK/EPA (btCollisionWorld::contactTest) for shape probes.
//
// Not thread-safe: a query reuses one probe object. Cheap to build (one per environment).
#pragma once

#include "goalbench/physics/scene.hpp"

#include <memory>
#include <vector>

namespace goalbench::physics {

class CollisionWorld {
 public:
  // The collision shapes of the scene's static bodies. Bodies that are not static are skipped
  // (they move; this world does not). Every shape type except Plane and Mesh is supported;
  // others throw std::invalid_argument naming the body and the shape.
  explicit CollisionWorld(const Scene& scene);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // Number of shapes (collision objects) in the world.
  int size() const;

  // Index (into Scene::bodies) of a static body with a shape that contains the point, boundary
  // included (closed shapes); -1 if none. Exact for boxes and spheres (a comparison in the shape's
  // frame), up to rounding of the world-to-shape transform.
  int body_containing(const Vec3& point) const;
  bool contains(const Vec3& point) const { return body_containing(point) >= 0; }

  // Indices (into Scene::bodies, ascending, unique) of the static bodies whose shapes the probe
  // penetrates (Bullet's signed distance < 0). The probe is a collision shape at `pose` (its
  // `local` pose composes after it): Box, Sphere, Capsule, Cylinder.
  std::vector<int> overlapping(const Shape& probe, const Pose& pose) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace goalbench::physics
