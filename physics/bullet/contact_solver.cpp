#include "contact_solver.hpp"

#include "drive_constraints.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace goalbench::physics::bullet {

void StepStartVelocities::capture(const btMultiBody* body) {
  if (trees_used_ == static_cast<int>(trees_.size())) trees_.emplace_back();
  auto& [tree, velocity] = trees_[trees_used_++];
  tree = body;
  const btScalar* v = body->getVelocityVector();
  velocity.assign(v, v + 6 + body->getNumDofs());
}

const btScalar* StepStartVelocities::of(const btMultiBody* body) const {
  for (int i = 0; i < trees_used_; ++i)
    if (trees_[i].first == body) return trees_[i].second.data();
  return nullptr;
}

const std::pair<btVector3, btVector3>* StepStartVelocities::of(const btRigidBody* body) const {
  for (const Body& b : bodies_)
    if (b.body == body) return &b.velocity;
  return nullptr;
}

void ContactSolver::convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) {
  // Bullet's multibody world solves two friction directions in its implicit cone, which is all
  // the backend asks of it; the rows below and the sweeps are that mode's.
  if (!(info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) || (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION))
    throw std::logic_error("bullet: the contact solver solves two friction directions in Bullet's implicit cone only");
  pyramids_.clear();
  edges_.resize(0);
  for (int i = 0; i < count; ++i) {
    btPersistentManifold* manifold = manifolds[i];
    const std::optional<SoftContact> soft =
        laws_ != nullptr ? laws_->soft(manifold->getBody0(), manifold->getBody1()) : std::nullopt;
    if (soft)
      convert_contact(manifold, info, &*soft);
    else if (!btMultiBodyLinkCollider::upcast(manifold->getBody0()) && !btMultiBodyLinkCollider::upcast(manifold->getBody1()))
      convertContact(manifold, info);
    else
      convert_contact(manifold, info, nullptr);
  }
  convert_constraint_rows(info);
  find_row_sparsity();
}

// As btMultiBodyConstraintSolver::convertMultiBodyContact, for Bullet's law. MuJoCo's law in a
// pyramidal world has MuJoCo's edge rows (convert_pyramid); in an elliptic one, rows on the normal
// and tangent axes as Bullet's, with MuJoCo's regularisers and references (elliptic_rows), and
// every point's torsional and rolling rows (Bullet gives them to four points).
void ContactSolver::convert_contact(btPersistentManifold* manifold, const btContactSolverInfo& info,
                                    const SoftContact* soft) {
  auto* object0 = const_cast<btCollisionObject*>(manifold->getBody0());
  auto* object1 = const_cast<btCollisionObject*>(manifold->getBody1());
  if (soft) leave_out_points(*manifold);
  int spinning_rows_left = soft ? manifold->getNumContacts() : 4;
  for (int j = 0; j < manifold->getNumContacts(); ++j) {
    btManifoldPoint& cp = manifold->getContactPoint(j);
    if (cp.getDistance() > manifold->getContactProcessingThreshold() || (soft && left_out_[j])) {
      cp.m_appliedImpulse = 0;  // no warm start for a point that comes back
      cp.m_prevRHS = 0;
      continue;
    }
    if (soft && laws_->pyramidal()) {
      convert_pyramid(manifold, cp, *soft, info);
      continue;
    }
    SoftRows law;
    if (soft) law = elliptic_rows(*soft, cp, info.m_timeStep);
    const int normal_index = m_multiBodyNormalContactConstraints.size();
    add_row(m_multiBodyNormalContactConstraints, RowKind::Normal, cp.m_normalWorldOnB, manifold, cp, -1,
            cp.m_combinedFriction, info, soft ? &law.normal : nullptr)
        .m_frictionIndex = m_multiBodyFrictionContactConstraints.size();
    btPlaneSpace1(cp.m_normalWorldOnB, cp.m_lateralFrictionDir1, cp.m_lateralFrictionDir2);
    cp.m_lateralFrictionDir1.normalize();
    cp.m_lateralFrictionDir2.normalize();
    if (spinning_rows_left > 0) {
      if (cp.m_combinedSpinningFriction > 0)
        add_row(m_multiBodySpinningFrictionContactConstraints, RowKind::Angular, cp.m_normalWorldOnB, manifold, cp,
                normal_index, cp.m_combinedSpinningFriction, info, soft ? &law.spinning : nullptr);
      if (cp.m_combinedRollingFriction > 0) {
        for (btVector3* direction : {&cp.m_lateralFrictionDir1, &cp.m_lateralFrictionDir2}) {
          applyAnisotropicFriction(object0, *direction, btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION);
          applyAnisotropicFriction(object1, *direction, btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION);
        }
        for (const btVector3* direction : {&cp.m_lateralFrictionDir1, &cp.m_lateralFrictionDir2})
          add_row(m_multiBodyTorsionalFrictionContactConstraints, RowKind::Angular, *direction, manifold, cp,
                  normal_index, cp.m_combinedRollingFriction, info, soft ? &law.rolling : nullptr);
      }
      --spinning_rows_left;
    }
    const bool cached = (info.m_solverMode & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING) &&
                        (cp.m_contactPointFlags & BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED);
    for (int d = 0; d < 2; ++d) {
      btVector3& direction = d == 0 ? cp.m_lateralFrictionDir1 : cp.m_lateralFrictionDir2;
      if (!cached) {
        applyAnisotropicFriction(object0, direction, btCollisionObject::CF_ANISOTROPIC_FRICTION);
        applyAnisotropicFriction(object1, direction, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      }
      add_row(m_multiBodyFrictionContactConstraints, RowKind::Friction, direction, manifold, cp, normal_index,
              cp.m_combinedFriction, info, soft ? &law.sliding : nullptr);
    }
    if (!cached && (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION))
      cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    if (cached) {
      // Bullet drops the normal row's warm-start impulse here (its velocity change stays applied).
      btMultiBodySolverConstraint& normal = m_multiBodyNormalContactConstraints[normal_index];
      normal.m_appliedImpulse = 0;
      normal.m_appliedPushImpulse = 0;
    }
  }
}

void ContactSolver::leave_out_points(const btPersistentManifold& manifold) {
  const int count = manifold.getNumContacts();
  const int kept = laws_->mujoco_points(manifold);
  for (int j = 0; j < count; ++j) {
    int deeper = 0;  // points before this one in the order (distance, index)
    for (int k = 0; k < count; ++k)
      if (manifold.getContactPoint(k).getDistance() < manifold.getContactPoint(j).getDistance() ||
          (manifold.getContactPoint(k).getDistance() == manifold.getContactPoint(j).getDistance() && k < j))
        ++deeper;
    left_out_[j] = deeper >= kept;
  }
}

btMultiBodySolverConstraint& ContactSolver::start_contact_row(btMultiBodyConstraintArray& rows,
                                                               btPersistentManifold* manifold, btManifoldPoint& cp,
                                                               int friction_index, btScalar dt) {
  const auto* link0 = btMultiBodyLinkCollider::upcast(manifold->getBody0());
  const auto* link1 = btMultiBodyLinkCollider::upcast(manifold->getBody1());
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_orgConstraint = nullptr;
  row.m_orgDofIndex = -1;
  row.m_frictionIndex = friction_index;
  row.m_multiBodyA = link0 ? link0->m_multiBody : nullptr;
  row.m_multiBodyB = link1 ? link1->m_multiBody : nullptr;
  row.m_linkA = link0 ? link0->m_link : -1;
  row.m_linkB = link1 ? link1->m_link : -1;
  row.m_solverBodyIdA = link0 ? -1 : getOrInitSolverBody(*const_cast<btCollisionObject*>(manifold->getBody0()), dt);
  row.m_solverBodyIdB = link1 ? -1 : getOrInitSolverBody(*const_cast<btCollisionObject*>(manifold->getBody1()), dt);
  row.m_originalContactPoint = &cp;
  return row;
}

// As btMultiBodyConstraintSolver's add*Constraint and setup*Constraint, with M^-1 J^T from the
// factorised inertia; with `soft`, MuJoCo's law (contact_solver_soft.cpp): the row's final velocity v solves
// (A + R) f dt = v_start + dt aref - v_free, as MuJoCo's semi-implicit Euler v = v_start + dt a.
btMultiBodySolverConstraint& ContactSolver::add_row(btMultiBodyConstraintArray& rows, RowKind kind,
                                                     const btVector3& direction, btPersistentManifold* manifold,
                                                     btManifoldPoint& cp, int friction_index, btScalar friction,
                                                     const btContactSolverInfo& info, const SoftRow* soft) {
  const btScalar dt = info.m_timeStep;
  btMultiBodySolverConstraint& row = start_contact_row(rows, manifold, cp, friction_index, dt);

  // Softness: cfm = 1 / (dt kp + kd), erp = dt kp / (dt kp + kd), per row kind as Bullet has it.
  btScalar cfm = info.m_globalCfm, erp = info.m_erp2;
  if (kind == RowKind::Friction) {
    cfm = info.m_frictionCFM;
    erp = info.m_frictionERP;
  } else if (kind == RowKind::Normal) {
    if (cp.m_contactPointFlags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
      if (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = cp.m_contactCFM;
      if (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = cp.m_contactERP;
    } else if (cp.m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
      const btScalar denom = std::max<btScalar>(dt * cp.m_combinedContactStiffness1 + cp.m_combinedContactDamping1, SIMD_EPSILON);
      cfm = 1 / denom;
      erp = dt * cp.m_combinedContactStiffness1 / denom;
    }
  }
  if (kind != RowKind::Angular) cfm /= dt;
  if (soft) cfm = btScalar(soft->regulariser);

  btScalar velocity = 0;
  double start = 0;
  double* start_velocity = soft ? &start : nullptr;
  const btScalar denom = setup_side(row, kind, true, direction, cp, info, velocity, start_velocity) +
                         setup_side(row, kind, false, direction, cp, info, velocity, start_velocity) + cfm;
  row.m_jacDiagABInv = denom > SIMD_EPSILON ? info.m_sor / denom : 0;  // 0 drops a singular row
  row.m_friction = friction;

  btScalar velocity_error = -velocity, positional_error = 0;
  if (soft) {
    const btScalar distance = cp.getDistance() + info.m_linearSlop;
    if (kind == RowKind::Normal && distance > 0)
      velocity_error -= distance / dt;  // MuJoCo has no row yet: only keep the gap from closing past zero
    else
      velocity_error += btScalar(start + dt * (-soft->damping * start - soft->stiffness * std::min<btScalar>(0, distance)));
  }
  if (soft && kind == RowKind::Normal) {
    row.m_lowerLimit = 0;
    row.m_upperLimit = 1e10f;
  } else if (soft) {
    row.m_lowerLimit = -friction;
    row.m_upperLimit = friction;
  } else if (kind == RowKind::Normal) {
    velocity_error += std::max<btScalar>(0, restitutionCurve(velocity, cp.m_combinedRestitution, info.m_restitutionVelocityThreshold));
    const btScalar distance = cp.getDistance() + info.m_linearSlop;
    if (distance > 0)
      velocity_error -= distance / dt;  // speculative: close the gap within the step, no more
    else
      positional_error = -distance * erp / dt;
    row.m_lowerLimit = 0;
    row.m_upperLimit = 1e10f;
  } else {
    if (kind == RowKind::Friction && (cp.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR))
      positional_error = -(cp.getPositionWorldOnA() - cp.getPositionWorldOnB()).dot(direction) * erp / dt;
    row.m_lowerLimit = -friction;
    row.m_upperLimit = friction;
  }
  row.m_rhs = (positional_error + velocity_error) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = cfm * row.m_jacDiagABInv;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  // A normal row starts from its last impulse, scaled to the new right-hand side, while that is
  // within a factor of two of the last one.
  if (kind == RowKind::Normal && (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) &&
      std::abs(cp.m_prevRHS) > 1e-5 && cp.m_prevRHS < 2 * row.m_rhs && row.m_rhs < 2 * cp.m_prevRHS) {
    const btScalar impulse = std::max<btScalar>(0, cp.m_appliedImpulse / cp.m_prevRHS * row.m_rhs * info.m_articulatedWarmstartingFactor);
    if (impulse != 0) warm_start(row, impulse);
  }
  return row;
}

btScalar ContactSolver::setup_side(btMultiBodySolverConstraint& row, RowKind kind, bool side_a,
                                   const btVector3& direction, const btManifoldPoint& cp,
                                   const btContactSolverInfo& info, btScalar& velocity, double* start) {
  const bool linear = kind != RowKind::Angular;
  const btVector3 n = side_a ? direction : -direction;
  const btVector3& point = side_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  btVector3& torque_axis = side_a ? row.m_relpos1CrossNormal : row.m_relpos2CrossNormal;
  btVector3& row_normal = side_a ? row.m_contactNormal1 : row.m_contactNormal2;
  row_normal = linear ? n : btVector3(0, 0, 0);

  if (btMultiBody* body = side_a ? row.m_multiBodyA : row.m_multiBodyB) {
    const int link = side_a ? row.m_linkA : row.m_linkB;
    const btVector3 origin = link < 0 ? body->getBasePos() : body->getLink(link).m_cachedWorldTransform.getOrigin();
    torque_axis = linear ? (point - origin).cross(n) : n;
    const int ndof = body->getNumDofs() + 6;
    const btVector3 zero(0, 0, 0);
    const btScalar* jacobian = fill_tree_side(row, side_a, body, link, point, linear ? zero : n, linear ? n : zero);
    const btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[side_a ? row.m_jacAindex : row.m_jacBindex];
    btScalar denom = 0;
    const btScalar* qdot = body->getVelocityVector();
    for (int i = 0; i < ndof; ++i) {
      denom += jacobian[i] * delta[i];
      velocity += qdot[i] * jacobian[i];
    }
    if (start) {
      const btScalar* qdot0 = start_.of(body);
      if (qdot0 == nullptr) throw std::logic_error("bullet: a tree's velocities at the step's start were not captured");
      for (int i = 0; i < ndof; ++i) *start += qdot0[i] * jacobian[i];
    }
    return denom;
  }

  btSolverBody& solver_body = m_tmpSolverBodyPool[side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB];
  const btRigidBody* rb = solver_body.m_originalBody;
  const btVector3 rel_pos = point - solver_body.getWorldTransform().getOrigin();
  torque_axis = linear ? rel_pos.cross(n) : n;
  btVector3& angular = side_a ? row.m_angularComponentA : row.m_angularComponentB;
  angular = rb ? rb->getInvInertiaTensorWorld() * torque_axis * rb->getAngularFactor() : btVector3(0, 0, 0);
  if (!rb) return 0;
  if (start && rb->getInvMass() > 0) {
    const auto* v0 = start_.of(rb);
    if (v0 == nullptr) throw std::logic_error("bullet: a body's velocities at the step's start were not captured");
    *start += linear ? (v0->first + v0->second.cross(rel_pos)).dot(n) : torque_axis.dot(v0->second);
  }
  if (linear) {
    // The velocity at the step's end without contacts, as Bullet takes it for these rows.
    const btScalar dt = info.m_timeStep;
    velocity += (rb->getVelocityInLocalPoint(rel_pos) + (rb->getTotalTorque() * rb->getInvInertiaTensorWorld() * dt).cross(rel_pos) +
                 rb->getTotalForce() * rb->getInvMass() * dt)
                    .dot(n);
  } else {
    velocity += torque_axis.dot(solver_body.m_angularVelocity);
  }
  return (linear ? rb->getInvMass() : 0) + angular.dot(torque_axis);
}

btScalar* ContactSolver::fill_tree_side(btMultiBodySolverConstraint& row, bool side_a, btMultiBody* body, int link,
                                        const btVector3& point, const btVector3& angular, const btVector3& linear) {
  const int ndof = body->getNumDofs() + 6;
  int& velocity_index = side_a ? row.m_deltaVelAindex : row.m_deltaVelBindex;
  velocity_index = body->getCompanionId();
  if (velocity_index < 0) {
    velocity_index = m_data.m_deltaVelocities.size();
    body->setCompanionId(velocity_index);
    m_data.m_deltaVelocities.resize(velocity_index + ndof);
  }
  int& jacobian_index = side_a ? row.m_jacAindex : row.m_jacBindex;
  jacobian_index = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(jacobian_index + ndof);
  m_data.m_deltaVelocitiesUnitImpulse.resize(jacobian_index + ndof);
  btScalar* jacobian = &m_data.m_jacobians[jacobian_index];
  btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[jacobian_index];
  if (const TreeDynamics* tree = tree_of(body)) {
    tree->jacobian(link, point, angular, linear, jacobian);
    tree->solve(jacobian, delta);
  } else {  // a tree Bullet's own passes serve this step
    body->fillConstraintJacobianMultiDof(link, point, angular, linear, jacobian, m_data.scratch_r, m_data.scratch_v,
                                         m_data.scratch_m);
    body->calcAccelerationDeltasMultiDof(jacobian, delta, m_data.scratch_r, m_data.scratch_v);
  }
  return jacobian;
}

void ContactSolver::apply_to_tree(const btMultiBodySolverConstraint& row, bool side_a, btScalar impulse) {
  const btMultiBody* body = side_a ? row.m_multiBodyA : row.m_multiBodyB;
  btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[side_a ? row.m_jacAindex : row.m_jacBindex];
  applyDeltaVee(delta, impulse, side_a ? row.m_deltaVelAindex : row.m_deltaVelBindex, body->getNumDofs() + 6);
}

void ContactSolver::warm_start(btMultiBodySolverConstraint& row, btScalar impulse) {
  row.m_appliedImpulse = impulse;
  for (const bool side_a : {true, false}) {
    if (side_a ? row.m_multiBodyA : row.m_multiBodyB) {
      apply_to_tree(row, side_a, impulse);
      continue;
    }
    btSolverBody& solver_body = m_tmpSolverBodyPool[side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB];
    if (const btRigidBody* rb = solver_body.m_originalBody)
      solver_body.internalApplyImpulse(
          (side_a ? row.m_contactNormal1 : row.m_contactNormal2) * solver_body.internalGetInvMass() * rb->getLinearFactor(),
          side_a ? row.m_angularComponentA : row.m_angularComponentB, impulse);
  }
}

// The multibody constraints' own rows and their warm start, the rest of Bullet's convertContacts.
void ContactSolver::convert_constraint_rows(const btContactSolverInfo& info) {
  for (int i = 0; i < m_tmpNumMultiBodyConstraints; ++i) {
    m_data.m_solverBodyPool = &m_tmpSolverBodyPool;
    m_data.m_fixedBodyId = m_fixedBodyId;
    btMultiBodyConstraint* constraint = m_tmpMultiBodyConstraints[i];
    if (auto* ours = dynamic_cast<StepStartRows*>(constraint)) ours->use_tree(tree_of(constraint->getMultiBodyA()));
    constraint->createConstraintRows(m_multiBodyNonContactConstraints, m_data, info);
  }
  const bool warm = info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING;
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[i];
    row.m_appliedImpulse =
        warm ? row.m_orgConstraint->getAppliedImpulse(row.m_orgDofIndex) * info.m_articulatedWarmstartingFactor : 0;
    if (row.m_appliedImpulse == 0) continue;
    for (const bool side_a : {true, false})
      if (side_a ? row.m_multiBodyA : row.m_multiBodyB) apply_to_tree(row, side_a, row.m_appliedImpulse);
  }
}

}  // namespace goalbench::physics::bullet
