// The solver's iterations: btMultiBodyConstraintSolver::solveSingleIteration and its row updates,
// with each row's J dv taken over the nonzero entries of its Jacobian (a contact on a fingertip
// moves the few joints above it, of the hand's 24 and a base's 6) and its M^-1 J^T applied over
// the range where it is nonzero. The terms skipped are exact zeros, so the sums are Bullet's, in
// its order: this file is built without fused multiply-adds (CMakeLists.txt), as Bullet is.
// Bullet also adds every row's velocity change to its tree's own buffer (applyDeltaVeeMultiDof2,
// over all dofs), the same sums as the solver's velocity changes: those are handed over once.
#include "contact_solver.hpp"

#include <algorithm>

namespace goalbench::physics::bullet {

btMultiBodyConstraintArray& ContactSolver::rows(RowArray which) {
  switch (which) {
    case NonContact: return m_multiBodyNonContactConstraints;
    case NormalContact: return m_multiBodyNormalContactConstraints;
    case FrictionContact: return m_multiBodyFrictionContactConstraints;
    case TorsionalFriction: return m_multiBodyTorsionalFrictionContactConstraints;
    case SpinningFriction: return m_multiBodySpinningFrictionContactConstraints;
    case PyramidEdges: return edges_;
    case kRowArrays: break;
  }
  return m_multiBodyNonContactConstraints;
}

void ContactSolver::find_row_sparsity() {
  nonzeros_.clear();
  for (int which = 0; which < kRowArrays; ++which) {
    btMultiBodyConstraintArray& array = rows(static_cast<RowArray>(which));
    std::vector<RowSparsity>& sparsity = sparsity_[which];
    sparsity.resize(array.size());
    for (int i = 0; i < array.size(); ++i)
      sparsity[i] = RowSparsity{side_sparsity(array[i], true), side_sparsity(array[i], false)};
  }
}

ContactSolver::RowSide ContactSolver::side_sparsity(const btMultiBodySolverConstraint& row, bool side_a) {
  RowSide side;
  side.nonzeros_begin = side.nonzeros_end = static_cast<int>(nonzeros_.size());
  const btMultiBody* body = side_a ? row.m_multiBodyA : row.m_multiBodyB;
  if (body == nullptr) return side;
  const int start = side_a ? row.m_jacAindex : row.m_jacBindex;
  const btScalar* jacobian = &m_data.m_jacobians[start];
  const btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[start];
  const int ndof = body->getNumDofs() + 6;
  for (int i = 0; i < ndof; ++i)
    if (jacobian[i] != 0) nonzeros_.push_back(i);
  side.nonzeros_end = static_cast<int>(nonzeros_.size());
  side.apply_begin = 0;
  while (side.apply_begin < ndof && delta[side.apply_begin] == 0) ++side.apply_begin;
  side.apply_end = ndof;
  while (side.apply_end > side.apply_begin && delta[side.apply_end - 1] == 0) --side.apply_end;
  return side;
}

btScalar ContactSolver::side_velocity_change(const btMultiBodySolverConstraint& row, bool side_a, const RowSide& side) {
  if (side_a ? row.m_multiBodyA : row.m_multiBodyB) {
    const btScalar* jacobian = &m_data.m_jacobians[side_a ? row.m_jacAindex : row.m_jacBindex];
    const btScalar* dv = &m_data.m_deltaVelocities[side_a ? row.m_deltaVelAindex : row.m_deltaVelBindex];
    btScalar sum = 0;
    for (int k = side.nonzeros_begin; k < side.nonzeros_end; ++k) sum += jacobian[nonzeros_[k]] * dv[nonzeros_[k]];
    return sum;
  }
  const int id = side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB;
  if (id < 0) return 0;
  btSolverBody& body = m_tmpSolverBodyPool[id];
  const btScalar zero = 0;  // Bullet starts its sum from zero
  return side_a ? zero + (row.m_contactNormal1.dot(body.internalGetDeltaLinearVelocity()) +
                          row.m_relpos1CrossNormal.dot(body.internalGetDeltaAngularVelocity()))
                : zero + (row.m_contactNormal2.dot(body.internalGetDeltaLinearVelocity()) +
                          row.m_relpos2CrossNormal.dot(body.internalGetDeltaAngularVelocity()));
}

void ContactSolver::apply_side(const btMultiBodySolverConstraint& row, bool side_a, const RowSide& side, btScalar impulse) {
  if (side_a ? row.m_multiBodyA : row.m_multiBodyB) {
    const btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[side_a ? row.m_jacAindex : row.m_jacBindex];
    btScalar* dv = &m_data.m_deltaVelocities[side_a ? row.m_deltaVelAindex : row.m_deltaVelBindex];
    for (int i = side.apply_begin; i < side.apply_end; ++i) dv[i] += delta[i] * impulse;
    return;
  }
  const int id = side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB;
  if (id < 0) return;
  btSolverBody& body = m_tmpSolverBodyPool[id];
  body.internalApplyImpulse((side_a ? row.m_contactNormal1 : row.m_contactNormal2) * body.internalGetInvMass(),
                            side_a ? row.m_angularComponentA : row.m_angularComponentB, impulse);
}

btScalar ContactSolver::unbounded_change(const btMultiBodySolverConstraint& row, const RowSparsity& sparsity) {
  btScalar delta = row.m_rhs - btScalar(row.m_appliedImpulse) * row.m_cfm;
  const btScalar velocity_a = side_velocity_change(row, true, sparsity.a);
  const btScalar velocity_b = side_velocity_change(row, false, sparsity.b);
  delta -= velocity_a * row.m_jacDiagABInv;
  delta -= velocity_b * row.m_jacDiagABInv;
  return delta;
}

namespace {

// Sets the row's impulse to `sum` (its impulse plus `delta`) held within [lower, upper]; returns
// the change that leaves.
btScalar bound_impulse(btMultiBodySolverConstraint& row, btScalar sum, btScalar delta, btScalar lower, btScalar upper) {
  if (sum < lower) {
    delta = lower - row.m_appliedImpulse;
    row.m_appliedImpulse = lower;
  } else if (sum > upper) {
    delta = upper - row.m_appliedImpulse;
    row.m_appliedImpulse = upper;
  } else {
    row.m_appliedImpulse = sum;
  }
  return delta;
}

}  // namespace

void ContactSolver::apply_row(const btMultiBodySolverConstraint& row, const RowSparsity& sparsity, btScalar impulse) {
  apply_side(row, true, sparsity.a, impulse);
  apply_side(row, false, sparsity.b, impulse);
}

btScalar ContactSolver::resolve_row(btMultiBodySolverConstraint& row, const RowSparsity& sparsity) {
  const btScalar delta = unbounded_change(row, sparsity);
  const btScalar change =
      bound_impulse(row, btScalar(row.m_appliedImpulse) + delta, delta, row.m_lowerLimit, row.m_upperLimit);
  apply_row(row, sparsity, change);
  return change / row.m_jacDiagABInv;
}

// Two friction rows of one contact, clipped together to the disc of radius mu * normal impulse.
btScalar ContactSolver::resolve_cone_rows(btMultiBodySolverConstraint& first, const RowSparsity& first_sparsity,
                                          btMultiBodySolverConstraint& second, const RowSparsity& second_sparsity) {
  btScalar change_first = unbounded_change(first, first_sparsity);
  btScalar change_second = unbounded_change(second, second_sparsity);
  const btScalar sum_first = btScalar(first.m_appliedImpulse) + change_first;
  const btScalar sum_second = btScalar(second.m_appliedImpulse) + change_second;
  if (sum_first * sum_first + sum_second * sum_second >= first.m_lowerLimit * second.m_lowerLimit) {
    const btScalar angle = btAtan2(sum_first, sum_second);
    const btScalar first_bound = btFabs(first.m_lowerLimit * btSin(angle));
    const btScalar second_bound = btFabs(second.m_lowerLimit * btCos(angle));
    change_first = bound_impulse(first, sum_first, change_first, -first_bound, first_bound);
    change_second = bound_impulse(second, sum_second, change_second, -second_bound, second_bound);
  } else {
    first.m_appliedImpulse = sum_first;
    second.m_appliedImpulse = sum_second;
  }
  apply_row(first, first_sparsity, change_first);
  apply_row(second, second_sparsity, change_second);
  return change_first / first.m_jacDiagABInv + change_second / second.m_jacDiagABInv;
}

// As btMultiBodyConstraintSolver::solveSingleIteration, less its setPosUpdated(false) calls (a
// flag Bullet never reads).
btScalar ContactSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                             btPersistentManifold** manifolds, int num_manifolds,
                                             btTypedConstraint** constraints, int num_constraints,
                                             const btContactSolverInfo& info, btIDebugDraw* debug) {
  // The rows between rigid bodies, swept by Bullet's own code.
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);

  // Joint rows, in alternating order.
  btScalar joint_residual = 0;
  const int joint_rows = m_multiBodyNonContactConstraints.size();
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    joint_residual = 0;
    for (int j = 0; j < joint_rows; ++j) {
      const int index = iteration & 1 ? j : joint_rows - 1 - j;
      const btScalar r = resolve_row(m_multiBodyNonContactConstraints[index], sparsity_[NonContact][index]);
      joint_residual = btMax(joint_residual, r * r);
    }
  }
  residual = btMax(residual, joint_residual);
  // Iterations past the contacts' count (a constraint's override asks for more) solve joints only.
  if (iteration >= info.m_numIterations) return residual;

  auto accumulate = [&residual](btScalar r) { residual = btMax(residual, r * r); };
  for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j)
    accumulate(resolve_row(m_multiBodyNormalContactConstraints[j], sparsity_[NormalContact][j]));
  // MuJoCo's pyramid edges, each a force >= 0 (as MuJoCo's PGS solves them).
  for (int j = 0; j < edges_.size(); ++j) accumulate(resolve_row(edges_[j], sparsity_[PyramidEdges][j]));

  // The limits of a friction row follow its contact's normal impulse.
  auto normal_impulse = [this](const btMultiBodySolverConstraint& row) -> btScalar {
    return m_multiBodyNormalContactConstraints[row.m_frictionIndex].m_appliedImpulse;
  };
  auto set_limits = [&](btMultiBodySolverConstraint& row) {
    const btScalar normal = normal_impulse(row);
    row.m_lowerLimit = -(row.m_friction * normal);
    row.m_upperLimit = row.m_friction * normal;
  };
  // The cone's rows (convertContacts refuses the other friction modes): spinning friction, then
  // rolling and sliding friction in pairs of rows clipped together.
  btMultiBodyConstraintArray& spinning = m_multiBodySpinningFrictionContactConstraints;
  for (int j = 0; j < spinning.size(); ++j)
    if (normal_impulse(spinning[j]) > 0) {
      set_limits(spinning[j]);
      accumulate(resolve_row(spinning[j], sparsity_[SpinningFriction][j]));
    }
  btMultiBodyConstraintArray& rolling = m_multiBodyTorsionalFrictionContactConstraints;
  for (int j = 0; j + 1 < rolling.size(); j += 2) {
    btMultiBodySolverConstraint& first = rolling[j];
    btMultiBodySolverConstraint& second = rolling[j + 1];
    if (normal_impulse(first) > 0 && first.m_frictionIndex == second.m_frictionIndex) {
      set_limits(first);
      set_limits(second);
      accumulate(resolve_cone_rows(first, sparsity_[TorsionalFriction][j], second, sparsity_[TorsionalFriction][j + 1]));
    }
  }
  btMultiBodyConstraintArray& friction = m_multiBodyFrictionContactConstraints;
  for (int j = 0; j + 1 < friction.size(); j += 2) {
    btMultiBodySolverConstraint& first = friction[j];
    btMultiBodySolverConstraint& second = friction[j + 1];
    if (first.m_frictionIndex == second.m_frictionIndex) {
      set_limits(first);
      set_limits(second);
      accumulate(resolve_cone_rows(first, sparsity_[FrictionContact][j], second, sparsity_[FrictionContact][j + 1]));
    }
  }
  return residual;
}

// The trees' velocity changes of the solve, to the trees' own buffers, which Bullet's world then
// adds to their velocities (processDeltaVeeMultiDof2). Every change went to the solver's buffer,
// in the order Bullet adds them to the tree's, and the tree's starts from zero: the same sums.
btScalar ContactSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                                      const btContactSolverInfo& info) {
  handed_over_.clear();
  for (int which = 0; which < kRowArrays; ++which) {
    const btMultiBodyConstraintArray& array = rows(static_cast<RowArray>(which));
    for (int i = 0; i < array.size(); ++i)
      for (btMultiBody* body : {array[i].m_multiBodyA, array[i].m_multiBodyB}) {
        if (body == nullptr || std::find(handed_over_.begin(), handed_over_.end(), body) != handed_over_.end()) continue;
        body->applyDeltaVeeMultiDof2(&m_data.m_deltaVelocities[body->getCompanionId()], 1);
        handed_over_.push_back(body);
      }
  }
  write_back_pyramids();
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, num_bodies, info);
}

}  // namespace goalbench::physics::bullet
