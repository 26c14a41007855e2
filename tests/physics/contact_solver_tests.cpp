// The Bullet backend's contact solver against Bullet's own multibody solver, on one scene: a
// fixed-base chain swinging onto a floor under joint limits, a box dropped on it, with sliding,
// spinning and rolling friction, in each of Bullet's friction modes.
#include "contact_solver.hpp"
#include "tree_dynamics.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace goalbench::physics::bullet {
namespace {

enum class Solver { Bullets, OursOnBulletsPasses, OursOnFactorisedTrees };

// One world of the scene, stepped by the chosen solver.
class Scene {
 public:
  Scene(Solver solver, int friction_mode) {
    if (solver == Solver::Bullets) {
      solver_ = std::make_unique<btMultiBodyConstraintSolver>();
    } else {
      solver_ = std::make_unique<ContactSolver>(trees_, start_);  // no contact laws: Bullet's rows
    }
    if (solver == Solver::OursOnFactorisedTrees)
      world_ = std::make_unique<MultiBodyWorld>(&dispatcher_, &broadphase_, solver_.get(), &configuration_, trees_);
    else
      world_ = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher_, &broadphase_, solver_.get(), &configuration_);
    world_->setGravity(btVector3(0, 0, -9.81));
    btContactSolverInfo& info = world_->getSolverInfo();
    info.m_numIterations = 20;
    info.m_solverMode = friction_mode | SOLVER_USE_ARTICULATED_WARMSTARTING;

    floor_body_ = std::make_unique<btRigidBody>(0, nullptr, &floor_);
    floor_body_->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.5)));
    floor_body_->setFriction(0.8);
    world_->addRigidBody(floor_body_.get());

    // Four links of 0.2 m about y, from a base 0.5 m up, starting level: they swing down onto the floor.
    const int links = 4;
    chain_ = std::make_unique<btMultiBody>(links, 0, btVector3(0, 0, 0), true, false);
    chain_->setBasePos(btVector3(0, 0, 0.5));
    for (int i = 0; i < links; ++i) {
      const btVector3 to_com = btVector3(0.1, 0, 0);
      chain_->setupRevolute(i, 0.5, btVector3(0.001, 0.002, 0.002), i - 1, btQuaternion::getIdentity(),
                            btVector3(0, 1, 0), i == 0 ? btVector3(0, 0, 0) : to_com, to_com, true);
    }
    chain_->finalizeMultiDof();
    chain_->setLinearDamping(0);
    chain_->setAngularDamping(0);
    chain_->setHasSelfCollision(false);
    chain_->setJointPos(1, 0.3);
    world_->addMultiBody(chain_.get());
    for (int i = 0; i < links; ++i) {
      auto collider = std::make_unique<btMultiBodyLinkCollider>(chain_.get(), i);
      collider->setCollisionShape(&capsule_);
      collider->setFriction(0.8);
      collider->setSpinningFriction(0.02);
      collider->setRollingFriction(0.002);
      chain_->getLink(i).m_collider = collider.get();
      world_->addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
      colliders_.push_back(std::move(collider));
    }
    btAlignedObjectArray<btQuaternion> rotations;
    btAlignedObjectArray<btVector3> origins;
    chain_->forwardKinematics(rotations, origins);
    chain_->updateCollisionObjectWorldTransforms(rotations, origins);
    // A limit on the second joint, which the fall drives it through.
    limit_ = std::make_unique<btMultiBodyJointLimitConstraint>(chain_.get(), 1, -0.2, 0.6);
    world_->addMultiBodyConstraint(limit_.get());

    btVector3 box_inertia;
    box_.calculateLocalInertia(0.2, box_inertia);
    box_body_ = std::make_unique<btRigidBody>(0.2, nullptr, &box_, box_inertia);
    box_body_->setWorldTransform(btTransform(btQuaternion(btVector3(1, 1, 0).normalized(), 0.4), btVector3(0.5, 0, 0.25)));
    box_body_->setFriction(0.6);
    box_body_->setRollingFriction(0.001);
    box_body_->setSpinningFriction(0.01);
    box_body_->setActivationState(DISABLE_DEACTIVATION);
    world_->addRigidBody(box_body_.get());
    for (auto& c : colliders_) c->setActivationState(DISABLE_DEACTIVATION);
  }
  ~Scene() {
    world_->removeRigidBody(box_body_.get());
    world_->removeMultiBodyConstraint(limit_.get());
    for (auto& c : colliders_) world_->removeCollisionObject(c.get());
    world_->removeMultiBody(chain_.get());
    world_->removeRigidBody(floor_body_.get());
  }

  void step() { world_->stepSimulation(0.002, 0, 0.002); }

  // Joint positions and velocities, then the box's position and velocity.
  std::vector<double> state() const {
    std::vector<double> s;
    for (int i = 0; i < chain_->getNumLinks(); ++i) {
      s.push_back(chain_->getJointPos(i));
      s.push_back(chain_->getJointVel(i));
    }
    for (const btVector3& v : {box_body_->getWorldTransform().getOrigin(), box_body_->getLinearVelocity()})
      for (int k = 0; k < 3; ++k) s.push_back(v[k]);
    return s;
  }
  int contact_points() const {
    int n = 0;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) n += dispatcher_.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }

 private:
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  StepTrees trees_;
  StepStartVelocities start_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  btBoxShape floor_{btVector3(5, 5, 0.5)};
  btCapsuleShapeX capsule_{0.02, 0.16};
  btBoxShape box_{btVector3(0.04, 0.04, 0.04)};
  std::unique_ptr<btRigidBody> floor_body_, box_body_;
  std::unique_ptr<btMultiBody> chain_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::unique_ptr<btMultiBodyJointLimitConstraint> limit_;
};

class ContactSolverModes : public testing::TestWithParam<int> {};

// Steps both worlds through the fall and the box's landing; they may differ by rounding only.
void expect_same_motion(Solver ours_solver, int friction_mode) {
  Scene bullets(Solver::Bullets, friction_mode), ours(ours_solver, friction_mode);
  int most_contacts = 0;
  for (int step = 0; step < 400; ++step) {
    bullets.step();
    ours.step();
    most_contacts = std::max(most_contacts, bullets.contact_points());
    const std::vector<double> a = ours.state(), b = bullets.state();
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-9) << "step " << step << ", entry " << i;
  }
  EXPECT_GE(most_contacts, 5);  // the chain and the box met the floor and each other
}

// Bullet's own passes give the rows their M^-1 J^T: our rows and sweeps are Bullet's.
TEST_P(ContactSolverModes, StepsAsBulletsSolverDoes) { expect_same_motion(Solver::OursOnBulletsPasses, GetParam()); }

// The trees' factorised inertia gives the rows and the forward dynamics instead.
TEST_P(ContactSolverModes, FactorisedTreesStepAsBulletsSolverDoes) {
  expect_same_motion(Solver::OursOnFactorisedTrees, GetParam());
}

// The modes the backend runs: Bullet's friction cone, with fixed friction directions per contact
// point for the scenes whose friction cone is pyramidal (the directions are cached).
INSTANTIATE_TEST_SUITE_P(FrictionModes, ContactSolverModes,
                         testing::Values(SOLVER_USE_2_FRICTION_DIRECTIONS,
                                         SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING |
                                             SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION),
                         [](const testing::TestParamInfo<int>& info) {
                           return std::string(info.param & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING ? "CachedDirections"
                                                                                                      : "Cone");
                         });

// Bullet's other friction modes are not the backend's and are refused, not solved differently.
TEST(ContactSolver, RefusesFrictionModesOtherThanTheCone) {
  for (const int mode : {0, SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_IMPLICIT_CONE_FRICTION}) {
    Scene ours(Solver::OursOnBulletsPasses, mode);
    EXPECT_THROW(ours.step(), std::logic_error) << "mode " << mode;
  }
}

}  // namespace
}  // namespace goalbench::physics::bullet
