// CollisionWorld on Bullet's collision pipeline (float64): a btCollisionWorld of static objects,
// one per shape, in a dynamic AABB tree broadphase. See collision.hpp.
#include "goalbench/physics/collision.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <algorithm>
#include <stdexcept>
#include <string>

static_assert(sizeof(btScalar) == sizeof(double), "CollisionWorld links Bullet's float64 build");

namespace goalbench::physics {
namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
btTransform bt(const Pose& p) {
  const Quat q = p.orientation.normalized();
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(p.position));
}

// Bullet's shapes with no collision margin, so that a box is exactly its half extents.
std::unique_ptr<btConvexShape> make_shape(const Shape& s, const std::string& owner) {
  std::unique_ptr<btConvexShape> shape;
  switch (s.type) {
    case ShapeType::Box: {
      auto box = std::make_unique<btBoxShape>(bt(s.size));
      box->setMargin(0.0);
      box->setImplicitShapeDimensions(bt(s.size));  // exact, not (h - margin) + margin
      shape = std::move(box);
      break;
    }
    case ShapeType::Sphere:
      shape = std::make_unique<btSphereShape>(s.size.x());  // its margin is its radius
      break;
    case ShapeType::Capsule:
      shape = std::make_unique<btCapsuleShapeZ>(s.size.x(), 2 * s.size.y());
      break;
    case ShapeType::Cylinder: {
      auto cylinder = std::make_unique<btCylinderShapeZ>(btVector3(s.size.x(), s.size.x(), s.size.y()));
      cylinder->setMargin(0.0);
      cylinder->setImplicitShapeDimensions(btVector3(s.size.x(), s.size.x(), s.size.y()));
      shape = std::move(cylinder);
      break;
    }
    case ShapeType::Ellipsoid:
    case ShapeType::Plane:
    case ShapeType::Mesh:
      throw std::invalid_argument("collision world: " + owner + ": shape type " + std::string(to_string(s.type)) +
                                  " is not supported (Box, Sphere, Capsule, Cylinder are)");
  }
  for (int i = 0; i < 3; ++i)
    if (!(s.size[i] >= 0.0) || (i == 0 && !(s.size[i] > 0.0)))
      throw std::invalid_argument("collision world: " + owner + ": shape size must be positive");
  return shape;
}

// Collects the bodies a probe penetrates.
struct PenetrationCallback final : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* probe = nullptr;
  std::vector<int>* bodies = nullptr;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (cp.getDistance() >= 0) return 0;
    const btCollisionObject* other = a->getCollisionObject() == probe ? b->getCollisionObject() : a->getCollisionObject();
    bodies->push_back(other->getUserIndex());
    return 0;
  }
};

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<std::unique_ptr<btConvexShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  // The shape of each object, as the point test needs it.
  struct Entry {
    const btCollisionObject* object;
    ShapeType type;
  };
  std::vector<Entry> entries;

  ~Impl() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
  }
};

CollisionWorld::CollisionWorld(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Body& body = scene.bodies[b];
    if (!body.is_static) continue;
    for (std::size_t i = 0; i < body.collision.size(); ++i) {
      const Shape& s = body.collision[i];
      if (!s.collides) continue;
      const std::string owner = "body '" + body.name + "' shape " + std::to_string(i);
      auto shape = make_shape(s, owner);
      auto object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(shape.get());
      object->setWorldTransform(bt(body.pose * s.local));
      object->setUserIndex(static_cast<int>(b));
      object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      impl_->world.addCollisionObject(object.get(), btBroadphaseProxy::StaticFilter,
                                      btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      impl_->entries.push_back({object.get(), s.type});
      impl_->shapes.push_back(std::move(shape));
      impl_->objects.push_back(std::move(object));
    }
  }
  impl_->world.updateAabbs();
}

CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::size() const { return static_cast<int>(impl_->objects.size()); }

int CollisionWorld::body_containing(const Vec3& point) const {
  // Broadphase: the objects whose (slightly padded) AABBs hold the point.
  struct Candidates final : btBroadphaseAabbCallback {
    const Impl* impl;
    btVector3 p;
    int found = -1;
    bool process(const btBroadphaseProxy* proxy) override {
      const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
      const btVector3 local = object->getWorldTransform().invXform(p);
      const btCollisionShape* shape = object->getCollisionShape();
      bool inside = false;
      switch (shape->getShapeType()) {
        case BOX_SHAPE_PROXYTYPE:
          inside = static_cast<const btBoxShape*>(shape)->isInside(local, 0.0);
          break;
        case SPHERE_SHAPE_PROXYTYPE: {
          const btScalar r = static_cast<const btSphereShape*>(shape)->getRadius();
          inside = local.length2() <= r * r;
          break;
        }
        default: {
          // Capsules and cylinders: Bullet's GJK against a point-sized sphere.
          btSphereShape dot(0.0);
          btCollisionObject probe;
          probe.setCollisionShape(&dot);
          probe.setWorldTransform(btTransform(btQuaternion::getIdentity(), p));
          struct Hit final : btCollisionWorld::ContactResultCallback {
            bool hit = false;
            btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                                     const btCollisionObjectWrapper*, int, int) override {
              hit = hit || cp.getDistance() <= 0;
              return 0;
            }
          } hit;
          const_cast<btCollisionWorld&>(impl->world).contactPairTest(&probe, const_cast<btCollisionObject*>(object), hit);
          inside = hit.hit;
          break;
        }
      }
      if (inside && (found < 0 || object->getUserIndex() < found)) found = object->getUserIndex();
      return true;
    }
  } candidates;
  candidates.impl = impl_.get();
  candidates.p = bt(point);
  impl_->broadphase.aabbTest(candidates.p, candidates.p, candidates);
  return candidates.found;
}

std::vector<int> CollisionWorld::overlapping(const Shape& probe, const Pose& pose) const {
  auto shape = make_shape(probe, "probe");
  btCollisionObject object;
  object.setCollisionShape(shape.get());
  object.setWorldTransform(bt(pose * probe.local));
  std::vector<int> bodies;
  PenetrationCallback callback;
  callback.probe = &object;
  callback.bodies = &bodies;
  impl_->world.contactTest(&object, callback);
  std::sort(bodies.begin(), bodies.end());
  bodies.erase(std::unique(bodies.begin(), bodies.end()), bodies.end());
  return bodies;
}

}  // namespace goalbench::physics
