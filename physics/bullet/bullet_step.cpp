// The Bullet backend's physics step (servo torques, explicit passive joint forces and free bodies'
// damping, then Bullet's step), its contact cache, dropped at every step() call (see
// bullet_world.cpp), and the contacts that cache holds.
#include "bullet_world_impl.hpp"

#include <cmath>

namespace goalbench::physics::bullet {
namespace {

void BulletWorld::update_kinematics(int articulation) {
  btMultiBody* body = articulations_[articulation].body.get();
  scratch_q_.resize(body->getNumLinks() + 1);
  scratch_v_.resize(body->getNumLinks() + 1);
  body->forwardKinematics(scratch_q_, scratch_v_);
  body->updateCollisionObjectWorldTransforms(scratch_q_, scratch_v_);
}

void BulletWorld::drop_contact_caches() {
  // Warm-start impulses of our rows are contact-cache-like state too.
  for (auto& a : articulations_)
    for (auto& c : a.constraints)
      for (int r = 0; r < c->getNumRows(); ++r) c->internalSetAppliedImpulse(r, 0);
  btOverlappingPairCache* cache = world_->getPairCache();
  btBroadphasePairArray& pairs = cache->getOverlappingPairArray();
  while (pairs.size() > 0) {
    btBroadphasePair& last = pairs[pairs.size() - 1];
    cache->removeOverlappingPair(last.m_pProxy0, last.m_pProxy1, dispatcher_.get());
  }
}

void BulletWorld::step(int n) {
  drop_contact_caches();
  contacts_stale_ = false;
  const bool mujoco_law = scene_.contact_law == ContactLaw::MuJoCo;
  for (int k = 0; k < n; ++k) {
    if (mujoco_law) {  // MuJoCo's reference accelerations take the velocities before anything acts
      start_velocities_.clear();
      for (const auto& a : articulations_) start_velocities_.capture(a.body.get());
      for (const BodyData& b : bodies_)
        if (b.body->getInvMass() > 0) start_velocities_.capture(b.body.get());
    }
    for (std::size_t s = 0; s < scene_.servos.size(); ++s) {
      const PositionServo& servo = scene_.servos[s];
      btMultiBody* body = articulations_[servo.articulation].body.get();
      const int link = articulations_[servo.articulation].owner[servo.link];
      double force = servo.kp * (controls_[s] - body->getJointPos(link)) - servo.kv * body->getJointVel(link);
      if (servo.force_range) force = std::clamp(force, (*servo.force_range)[0], (*servo.force_range)[1]);
      body->addJointTorque(link, force);
    }
    for (const ExplicitPassive& p : explicit_passive_) {
      btMultiBody* body = articulations_[p.articulation].body.get();
      const double v = body->getJointVel(p.link);
      // Dry friction as a torque (a solver row per joint would cost a pass over the tree each): at
      // most the friction loss, and with the damping no more than stops the link's own inertia
      // within the step, so it holds a load below the friction loss to a creep of one step's gain.
      // (Damped implicitly, through I + dt c, the damping alone never stops it.)
      const double stopping =
          (p.implicit_damping ? p.own_inertia / scene_.timestep
                              : std::max(0.0, p.own_inertia / scene_.timestep - p.damping)) * std::abs(v);
      const double friction = std::copysign(std::min(p.friction_loss, stopping), v);
      body->addJointTorque(p.link, -p.damping * v - friction);
    }
    for (BodyData& b : bodies_) {
      if (!b.damped) continue;
      // MuJoCo's Euler: v' = (M + dt C)^-1 (M v + dt f) before the constraints. Bullet adds dt g
      // after this, so the linear part is kept as (v + dt g) k - dt g; the angular per principal
      // axis, in the body's frame (Bullet's inertia is diagonal there).
      btRigidBody* body = b.body.get();
      const btVector3 gravity_step = body->getGravity() * btScalar(scene_.timestep);
      body->setLinearVelocity((body->getLinearVelocity() + gravity_step) * btScalar(b.keep_linear) - gravity_step);
      const btMatrix3x3& axes = body->getWorldTransform().getBasis();
      body->setAngularVelocity(axes * (b.keep_angular * (body->getAngularVelocity() * axes)));
    }
    for (StepStartRows* rows : step_start_rows_) rows->capture_start_velocities();
    world_->stepSimulation(scene_.timestep, 0, scene_.timestep);
    time_ += scene_.timestep;
  }
  // Link frames as restore() computes them, so reads after a step and after a restore agree to the bit.
  for (std::size_t a = 0; a < articulations_.size(); ++a) update_kinematics(static_cast<int>(a));
}

std::vector<Contact> BulletWorld::contacts() const {
  if (contacts_stale_) {
    // Collision detection alone: it fills the contact cache, which the next step() drops anyway.
    world_->performDiscreteCollisionDetection();
    contacts_stale_ = false;
  }
  std::vector<Contact> out;
  for (int m = 0; m < dispatcher_->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      if (pt.getDistance() > kMargin) continue;
      out.push_back({collider_frame(manifold->getBody0()), collider_frame(manifold->getBody1()), eig(pt.getPositionWorldOnB()),
                     eig(pt.m_normalWorldOnB), pt.getDistance(), pt.getAppliedImpulse()});
    }
  }
  return out;
}

}  // namespace
}  // namespace goalbench::physics::bullet
