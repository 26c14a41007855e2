// The Bullet backend: articulations become btMultiBody trees (fixed links merged into their
// moving parent), bodies become btRigidBody, welds and joint damping become solver rows
// (drive_constraints.hpp), servos apply joint torques at every physics step.
//
// Exact save/restore: the only state Bullet keeps besides positions and velocities is its contact
// cache (persistent manifolds, overlapping pairs). It is dropped at the start of every step() call
// and rebuilt in a fixed order (a simple broadphase, no sleeping, no randomised solver order), so
// the State vector alone determines what follows.
//
// The world is assembled here; bullet_world_impl.hpp lists the files that hold its parts.
#include "bullet_world.hpp"

#include "bullet_world_impl.hpp"

namespace goalbench::physics {
namespace bullet {
namespace {

BulletWorld::BulletWorld(const Scene& scene) : scene_(scene) {
  install_contact_callbacks();

  configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = make_pair_dispatcher(configuration_.get());
  broadphase_ = make_filtered_broadphase();
  solver_ = std::make_unique<ContactSolver>(trees_, start_velocities_);
  world_ = std::make_unique<MultiBodyWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), configuration_.get(),
                                            trees_);
  world_->setGravity(bt(scene_.gravity));
  world_->setForceUpdateAllAabbs(false);  // static bodies never move: no box updates for them
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = scene_.solver_iterations;
  info.m_timeStep = scene_.timestep;
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  // Our rows start from their last impulses (within one step() call: drop_contact_caches() clears
  // them), so few iterations converge.
  info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  // The pyramid's fixed friction directions (pyramid_friction), kept by the solver. The world
  // already solves two friction directions per contact.
  if (scene_.friction_cone == FrictionCone::Pyramidal) info.m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;

  for (std::size_t i = 0; i < scene_.articulations.size(); ++i) build_articulation(static_cast<int>(i));
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) build_body(static_cast<int>(i));

  find_inverse_weights();
  install_pair_filter();

  controls_.assign(scene_.servos.size(), 0.0);
  build_welds();

  std::size_t max_links = 1;
  for (const auto& a : articulations_) max_links = std::max<std::size_t>(max_links, a.body->getNumLinks() + 1);
  scratch_omega_.resize(max_links);
  scratch_vel_.resize(max_links);
}

BulletWorld::~BulletWorld() {
  for (auto& a : articulations_) {
    for (auto& c : a.constraints) world_->removeMultiBodyConstraint(c.get());
    for (auto& c : a.colliders) world_->removeCollisionObject(c.get());
    world_->removeMultiBody(a.body.get());
  }
  for (auto& b : bodies_) world_->removeRigidBody(b.body.get());
}

}  // namespace
}  // namespace bullet

std::unique_ptr<World> make_bullet_world(const Scene& scene) { return std::make_unique<bullet::BulletWorld>(scene); }

#ifdef GOALBENCH_BULLET_F32
// The plugin's entry point, found with dlsym by load_plugin_world().
extern "C" __attribute__((visibility("default"))) World* goalbench_make_world(const Scene* scene) {
  return new bullet::BulletWorld(*scene);
}
#endif

}  // namespace goalbench::physics
