// The Bullet backend's collision shapes: the description's shapes as Bullet's, one per collision
// object or a compound of them.
#include "bullet_world_impl.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <stdexcept>

namespace goalbench::physics::bullet {
namespace {

// An ellipsoid of semi-axes a: its support point in direction v is A^2 v / |A v| with A = diag(a).
// Its core is the ellipsoid shrunk by the margin, which Bullet adds back around it.
class EllipsoidShape final : public btConvexInternalShape {
 public:
  explicit EllipsoidShape(const btVector3& semi_axes) : semi_axes_(semi_axes) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(kMargin);
  }
  void setMargin(btScalar margin) override {
    btConvexInternalShape::setMargin(margin);
    core_ = semi_axes_ - btVector3(margin, margin, margin);
  }
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& v) const override {
    const btVector3 av = v * core_;
    const btScalar n = av.length();
    return n > SIMD_EPSILON ? av * core_ / n : btVector3(core_.x(), 0, 0);
  }
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* v, btVector3* out, int n) const override {
    for (int i = 0; i < n; ++i) out[i] = localGetSupportingVertexWithoutMargin(v[i]);
  }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override {
    const btVector3 a2 = semi_axes_ * semi_axes_;
    inertia = mass / 5 * btVector3(a2.y() + a2.z(), a2.x() + a2.z(), a2.x() + a2.y());
  }
  // Closed form of Bullet's getAabbSlow, which asks for six support points (and adds the margin
  // twice): the extent along world axis i is |core * row i of the basis|. Compound collisions ask
  // for the object's box once per child shape of every nearby link.
  void getAabb(const btTransform& t, btVector3& lo, btVector3& hi) const override {
    const btMatrix3x3& r = t.getBasis();
    const btScalar pad = 2 * getMargin();
    const btVector3 half((r[0] * core_).length() + pad, (r[1] * core_).length() + pad, (r[2] * core_).length() + pad);
    lo = t.getOrigin() - half;
    hi = t.getOrigin() + half;
  }
  const char* getName() const override { return "Ellipsoid"; }

 private:
  btVector3 semi_axes_;
  btVector3 core_;
};


btCollisionShape* BulletWorld::make_shape(const Shape& s, const std::string& owner) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.type) {
    case ShapeType::Box: shape = std::make_unique<btBoxShape>(bt(s.size)); break;
    case ShapeType::Sphere: shape = std::make_unique<btSphereShape>(s.size.x()); break;
    case ShapeType::Capsule: shape = std::make_unique<btCapsuleShapeZ>(s.size.x(), 2 * s.size.y()); break;
    case ShapeType::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.size.x(), s.size.x(), s.size.y()));
      break;
    case ShapeType::Plane:
      // A slab 1 km wide below the plane instead of Bullet's infinite plane, whose unbounded box
      // would pair it with every collider in the broad phase.
      shape = std::make_unique<btBoxShape>(btVector3(500, 500, 0.5));
      break;
    case ShapeType::Ellipsoid:
      shape = std::make_unique<EllipsoidShape>(bt(s.size));
      break;
    case ShapeType::Mesh: {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vec3& v : s.mesh->vertices) hull->addPoint(bt(v.cwiseProduct(s.size)), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      shape = std::move(hull);
      break;
    }
  }
  if (!shape) throw std::invalid_argument("bullet: " + owner + ": unsupported shape");
  // A box with a margin keeps its size but rounds its edges and corners by it (its core shrinks
  // by the margin, which GJK adds back around it): 0.41 mm too far at an edge, 0.73 at a corner,
  // and the hand's block rests on the fingers by its edges. MuJoCo's box is sharp and under its
  // law a depth is a force, so there boxes have no margin (tested by
  // Physics.ContactDepthIsTheShapesTrueOverlap); box-box pairs take Bullet's box-box detector,
  // sharp either way. Fetch and Panda,
  // calibrated on Bullet's law, keep the margin; so does the float build, whose GJK misses a
  // capsule's cap tilted onto a sharp box's face (no contact within 3 mm of overlap).
#ifdef BT_USE_DOUBLE_PRECISION
  const bool sharp = s.type == ShapeType::Box && scene_.contact_law == ContactLaw::MuJoCo;
#else
  const bool sharp = false;
#endif
  shape->setMargin(sharp ? 0.0 : kMargin);
  shape_types_[shape.get()] = s.type;
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

// One shape as it is when it sits at the Bullet frame; else a compound of all.
btCollisionShape* BulletWorld::make_owner_shape(const Gathered& g, const Pose& principal, const std::string& owner) {
  if (g.shapes.empty()) return nullptr;
  if (g.mixed_softness)
    throw std::invalid_argument("bullet: " + owner + ": shapes of different contact softness in one rigid part are not "
                                "supported (Bullet takes one per collision object)");
  const Pose to_bullet = principal.inverse();
  if (g.shapes.size() == 1 && g.shapes[0].first->type != ShapeType::Plane) {
    const Pose local = to_bullet * g.shapes[0].second;
    if (local.position.norm() < 1e-12 && local.orientation.angularDistance(Quat::Identity()) < 1e-12)
      return make_shape(*g.shapes[0].first, owner);
  }
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(g.shapes.size()));
  for (const auto& [shape, pose] : g.shapes) {
    Pose local = to_bullet * pose;
    if (shape->type == ShapeType::Plane) local = local * Pose{Vec3(0, 0, -0.5), Quat::Identity()};
    compound->addChildShape(bt(local), make_shape(*shape, owner));
  }
  compound->setMargin(kMargin);
  shapes_.push_back(std::move(compound));
  return shapes_.back().get();
}

}  // namespace
}  // namespace goalbench::physics::bullet
