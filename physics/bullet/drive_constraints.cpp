#include "drive_constraints.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>

namespace goalbench::physics::bullet {

int island_of(const btMultiBody* body) {
  // A fixed base's collider is static and in no island (tag -1): take the first moving link's.
  if (const btMultiBodyLinkCollider* col = body->getBaseCollider(); col && col->getIslandTag() >= 0)
    return col->getIslandTag();
  for (int i = 0; i < body->getNumLinks(); ++i)
    if (const btMultiBodyLinkCollider* col = body->getLink(i).m_collider; col && col->getIslandTag() >= 0)
      return col->getIslandTag();
  return -1;
}

namespace {

constexpr double kUnbounded = 1e30;

void init_row(btMultiBodySolverConstraint& row, btMultiBodyConstraint* owner, int dof,
              const btMultiBodyJacobianData& data) {
  row.m_orgConstraint = owner;
  row.m_orgDofIndex = dof;
  row.m_relpos1CrossNormal.setZero();
  row.m_contactNormal1.setZero();
  row.m_relpos2CrossNormal.setZero();
  row.m_contactNormal2.setZero();
  row.m_angularComponentA.setZero();
  row.m_angularComponentB.setZero();
  row.m_solverBodyIdA = data.m_fixedBodyId;
  row.m_solverBodyIdB = data.m_fixedBodyId;
}

// MuJoCo's reference acceleration of a soft constraint with error e and velocity v.
double reference_acceleration(const Softness& s, double error, double velocity) {
  const double d = s.impedance, tc = s.time_constant, r = s.damping_ratio;
  const double b = 2.0 / (d * tc);
  const double k = 1.0 / (d * tc * tc * r * r);
  return -b * velocity - k * error;
}

// Makes `row` soft: its final velocity is d v_ref + (1 - d) v_free (see the header).
void set_soft_target(btMultiBodySolverConstraint& row, double free_velocity, double reference_velocity,
                     double impedance) {
  row.m_rhs = (reference_velocity - free_velocity) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = (1.0 - impedance) / impedance;
}

}  // namespace

StepStartRows::StepStartRows(btMultiBody* body, int link, int rows, int type)
    : btMultiBodyConstraint(body, nullptr, link, -1, rows, false, type), start_qdot_(6 + body->getNumDofs(), 0.0) {}

void StepStartRows::capture_start_velocities() {
  const btScalar* v = m_bodyA->getVelocityVector();
  for (std::size_t i = 0; i < start_qdot_.size(); ++i) start_qdot_[i] = v[i];
}

double StepStartRows::start_velocity(const btMultiBodySolverConstraint& row, const btMultiBodyJacobianData& data) const {
  const btScalar* jac = &data.m_jacobians[row.m_jacAindex];
  double v = 0;
  for (std::size_t i = 0; i < start_qdot_.size(); ++i) v += jac[i] * start_qdot_[i];
  return v;
}

btScalar StepStartRows::fill_row(btMultiBodySolverConstraint& row, btMultiBodyJacobianData& data,
                                 const btScalar* jacobian, btScalar lower, btScalar upper) const {
  row.m_multiBodyA = m_bodyA;
  row.m_multiBodyB = nullptr;
  row.m_linkA = m_linkA;
  row.m_linkB = -1;
  const int ndof = m_bodyA->getNumDofs() + 6;
  row.m_deltaVelAindex = m_bodyA->getCompanionId();
  if (row.m_deltaVelAindex < 0) {
    row.m_deltaVelAindex = data.m_deltaVelocities.size();
    m_bodyA->setCompanionId(row.m_deltaVelAindex);
    data.m_deltaVelocities.resize(row.m_deltaVelAindex + ndof);
  }
  row.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(row.m_jacAindex + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(row.m_jacAindex + ndof);
  btScalar* jac = &data.m_jacobians[row.m_jacAindex];
  std::copy(jacobian, jacobian + ndof, jac);
  btScalar* delta = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  if (tree_ != nullptr)
    tree_->solve(jac, delta);
  else
    m_bodyA->calcAccelerationDeltasMultiDof(jac, delta, data.scratch_r, data.scratch_v);
  btScalar inverse_inertia = 0, velocity = 0;
  const btScalar* qdot = m_bodyA->getVelocityVector();
  for (int i = 0; i < ndof; ++i) {
    inverse_inertia += jac[i] * delta[i];
    velocity += jac[i] * qdot[i];
  }
  row.m_jacDiagABInv = inverse_inertia > SIMD_EPSILON ? 1 / inverse_inertia : 0;  // 0 drops a row the tree cannot move along
  row.m_friction = 0;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  row.m_rhs = -velocity * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = 0;
  row.m_lowerLimit = lower;
  row.m_upperLimit = upper;
  return velocity;
}

void StepStartRows::add_limit_rows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                   const btContactSolverInfo& info, int first, double x, double x_dot0,
                                   const std::array<double, 2>& range, const Softness& softness) {
  for (int side = 0; side < 2; ++side) {
    // The row coordinate s = +-(x - bound) is negative while the bound is passed.
    const double sign = side == 0 ? 1.0 : -1.0;
    const double s = sign * (x - range[side]);
    if (s >= 0) continue;
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    init_row(row, this, first + side, data);
    const btScalar free_velocity = fill_row(row, data, jacobianA(first + side), 0, kUnbounded);
    const double s_dot0 = sign * x_dot0;
    set_soft_target(row, free_velocity, s_dot0 + info.m_timeStep * reference_acceleration(softness, s, s_dot0),
                    softness.impedance);
  }
}

SoftWeldConstraint::SoftWeldConstraint(btMultiBody* body, int link, const btVector3& pivot_in_link,
                                       const btQuaternion& frame_in_link, const Softness& softness)
    : StepStartRows(body, link, 6, MULTIBODY_CONSTRAINT_FIXED),
      pivot_in_link_(pivot_in_link),
      frame_in_link_(frame_in_link),
      jacobians_(6 * (6 + body->getNumDofs()), 0.0),
      softness_(softness) {
  m_data.resize(6);
}

void SoftWeldConstraint::fill_jacobians(const btVector3& pivot) {
  const int width = 6 + m_bodyA->getNumDofs();
  std::fill(jacobians_.begin(), jacobians_.end(), 0.0);
  // Base columns: angular then linear, as Bullet lays them out.
  const btVector3 base = m_bodyA->getBasePos();
  for (int axis = 0; axis < 3; ++axis) {
    btVector3 unit(0, 0, 0);
    unit[axis] = 1;
    const btVector3 lever = (pivot - base).cross(unit);  // linear row along `unit`: (p - b) x n
    for (int k = 0; k < 3; ++k) {
      jacobians_[axis * width + k] = lever[k];
      jacobians_[axis * width + 3 + k] = unit[k];
      jacobians_[(3 + axis) * width + k] = unit[k];
    }
  }
  for (int link = m_linkA; link >= 0; link = m_bodyA->getLink(link).m_parent) {
    const btMultibodyLink& l = m_bodyA->getLink(link);
    const btMatrix3x3& rotation = l.m_cachedWorldTransform.getBasis();
    const int column = 6 + l.m_dofOffset;
    btVector3 angular(0, 0, 0), linear;
    if (l.m_jointType == btMultibodyLink::eRevolute) {
      angular = rotation * l.m_axes[0].m_topVec;
      const btVector3 joint_point = l.m_cachedWorldTransform.getOrigin() - rotation * l.m_dVector;
      linear = angular.cross(pivot - joint_point);
    } else if (l.m_jointType == btMultibodyLink::ePrismatic) {
      linear = rotation * l.m_axes[0].m_bottomVec;
    } else {
      continue;  // fixed links carry no dof
    }
    for (int axis = 0; axis < 3; ++axis) {
      jacobians_[axis * width + column] = linear[axis];
      jacobians_[(3 + axis) * width + column] = angular[axis];
    }
  }
}

void SoftWeldConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                              const btContactSolverInfo& info) {
  const btTransform link = m_linkA < 0 ? m_bodyA->getBaseWorldTransform() : m_bodyA->getLink(m_linkA).m_cachedWorldTransform;
  const btVector3 pivot = link * pivot_in_link_;
  const btQuaternion frame = link.getRotation() * frame_in_link_;
  const btVector3 linear_error = pivot - target_position_;
  btQuaternion rotation_error = frame * target_orientation_.inverse();
  if (rotation_error.getW() < 0) rotation_error = -rotation_error;  // the short way round
  const btVector3 angular_error = rotation_error.getAxis() * rotation_error.getAngle();
  const btScalar dt = info.m_timeStep;
  const int first = rows.size();
  double free_velocity[6], inverse_inertia[6];
  fill_jacobians(pivot);
  const int width = 6 + m_bodyA->getNumDofs();
  for (int i = 0; i < 6; ++i) {
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    init_row(row, this, i, data);
    free_velocity[i] = fill_row(row, data, &jacobians_[i * width], -kUnbounded, kUnbounded);
    // Bullet stores 0 for a row the link cannot move along (a singular pose).
    inverse_inertia[i] = row.m_jacDiagABInv > 0 ? 1.0 / row.m_jacDiagABInv : 0.0;
  }
  // The regulariser R = (1 - d) / d W uses one weight W for the three linear and one for the three
  // angular rows (their mean inverse inertia), as MuJoCo weighs by body rather than by row: near a
  // singular arm pose one row's inverse inertia vanishes, and a per-row R would let that row
  // demand unbounded joint velocities.
  const double weight[2] = {(inverse_inertia[0] + inverse_inertia[1] + inverse_inertia[2]) / 3,
                            (inverse_inertia[3] + inverse_inertia[4] + inverse_inertia[5]) / 3};
  const double d = softness_.impedance;
  for (int i = 0; i < 6; ++i) {
    btMultiBodySolverConstraint& row = rows[first + i];
    const double error = i >= 3 ? angular_error[i % 3] : linear_error[i % 3];
    const double v0 = start_velocity(row, data);
    const double reference = v0 + dt * reference_acceleration(softness_, error, v0);
    const double compliance = (1.0 - d) / d * weight[i / 3];
    const double total = inverse_inertia[i] + compliance;
    const double scale = total > 0 ? 1.0 / total : 0.0;
    row.m_jacDiagABInv = scale;
    row.m_rhs = (reference - free_velocity[i]) * scale;
    row.m_rhsPenetration = 0;
    row.m_cfm = compliance * scale;
  }
}

// Rows per joint in JointDrivesConstraint, with fixed Jacobians: passive (+1), lower limit (+1),
// upper limit (-1), dry friction (+1).
constexpr int kJointRows = 4;

JointDrivesConstraint::JointDrivesConstraint(btMultiBody* body, std::vector<Joint> joints)
    : StepStartRows(body, joints.front().link, kJointRows * static_cast<int>(joints.size()),
                    MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
      joints_(std::move(joints)) {
  allocateJacobiansMultiDof();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const int dof = 6 + m_bodyA->getLink(joints_[j].link).m_dofOffset;
    for (int r = 0; r < kJointRows; ++r) {
      btScalar* jac = jacobianA(kJointRows * static_cast<int>(j) + r);
      for (int k = 0; k < m_jacSizeBoth; ++k) jac[k] = 0;
      jac[dof] = r == 2 ? -1 : 1;
    }
  }
  m_numDofsFinalized = m_jacSizeBoth;
}

void JointDrivesConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                                 const btContactSolverInfo& info) {
  const btScalar dt = info.m_timeStep;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    const int base_row = kJointRows * static_cast<int>(j);
    const double v0 = start_qdot_[6 + m_bodyA->getLink(joint.link).m_dofOffset];
    if (joint.damping > 0 || joint.armature > 0) {
      btMultiBodySolverConstraint& row = rows.expandNonInitializing();
      init_row(row, this, base_row, data);
      const btScalar free_velocity = fill_row(row, data, jacobianA(base_row), -kUnbounded, kUnbounded);
      // A soft row with compliance R = 1 / (c dt + a) towards v* = a v0 / (c dt + a); m_jacDiagABInv
      // holds 1 / A, A the row's inverse effective inertia.
      const double stiffness = joint.damping * dt + joint.armature;
      const double compliance = 1.0 / stiffness;
      const double scale = 1.0 / (1.0 / row.m_jacDiagABInv + compliance);
      row.m_jacDiagABInv = scale;
      row.m_rhs = (joint.armature * v0 / stiffness - free_velocity) * scale;
      row.m_rhsPenetration = 0;
      row.m_cfm = compliance * scale;
    }
    if (joint.friction_loss > 0) {
      // Stops the joint within one step, with an impulse bounded by the friction-loss torque.
      btMultiBodySolverConstraint& row = rows.expandNonInitializing();
      init_row(row, this, base_row + 3, data);
      const btScalar bound = joint.friction_loss * dt;
      const btScalar free_velocity = fill_row(row, data, jacobianA(base_row + 3), -bound, bound);
      row.m_rhs = -free_velocity * row.m_jacDiagABInv;
      row.m_rhsPenetration = 0;
      row.m_cfm = 0;
    }
    if (joint.limits)
      add_limit_rows(rows, data, info, base_row + 1, m_bodyA->getJointPos(joint.link), v0, *joint.limits,
                     joint.limit_softness);
  }
}

TendonLimitsConstraint::TendonLimitsConstraint(btMultiBody* body, std::vector<Tendon> tendons)
    : StepStartRows(body, tendons.front().terms.front().first, 2 * static_cast<int>(tendons.size()),
                    MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
      tendons_(std::move(tendons)) {
  // Two rows per tendon: lower limit (+coef), upper limit (-coef).
  allocateJacobiansMultiDof();
  for (std::size_t t = 0; t < tendons_.size(); ++t)
    for (int side = 0; side < 2; ++side) {
      btScalar* jac = jacobianA(2 * static_cast<int>(t) + side);
      for (int k = 0; k < m_jacSizeBoth; ++k) jac[k] = 0;
      for (const auto& [link, coef] : tendons_[t].terms)
        jac[6 + m_bodyA->getLink(link).m_dofOffset] += side == 0 ? coef : -coef;
    }
  m_numDofsFinalized = m_jacSizeBoth;
}

void TendonLimitsConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                                  const btContactSolverInfo& info) {
  for (std::size_t t = 0; t < tendons_.size(); ++t) {
    const Tendon& tendon = tendons_[t];
    double length = 0, length_rate0 = 0;
    for (const auto& [link, coef] : tendon.terms) {
      length += coef * m_bodyA->getJointPos(link);
      length_rate0 += coef * start_qdot_[6 + m_bodyA->getLink(link).m_dofOffset];
    }
    add_limit_rows(rows, data, info, 2 * static_cast<int>(t), length, length_rate0, tendon.range, tendon.softness);
  }
}

}  // namespace goalbench::physics::bullet
