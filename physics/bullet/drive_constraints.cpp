#include "drive_constraints.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>

namespace goalbench::physics::bullet {

namespace {

constexpr double kUnbounded = 1e30;

btTransform link_world_transform(const btMultiBody* body, int link) {
  return link < 0 ? body->getBaseWorldTransform() : body->getLink(link).m_cachedWorldTransform;
}

int island_of(const btMultiBody* body) {
  if (const btMultiBodyLinkCollider* col = body->getBaseCollider()) return col->getIslandTag();
  for (int i = 0; i < body->getNumLinks(); ++i)
    if (const btMultiBodyLinkCollider* col = body->getLink(i).m_collider) return col->getIslandTag();
  return -1;
}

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

// Replaces the row's target: the solver drives the row to change its velocity by dv.
void set_velocity_change(btMultiBodySolverConstraint& row, double dv, double cfm) {
  row.m_rhs = dv * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = cfm;
}

}  // namespace

SoftWeldConstraint::SoftWeldConstraint(btMultiBody* body, int link, const btVector3& pivot_in_link,
                                       const btQuaternion& frame_in_link, double time_constant,
                                       double damping_ratio, double impedance)
    : btMultiBodyConstraint(body, nullptr, link, -1, 6, false, MULTIBODY_CONSTRAINT_FIXED),
      pivot_in_link_(pivot_in_link),
      frame_in_link_(frame_in_link),
      stiffness_(1.0 / (impedance * impedance * time_constant * time_constant * damping_ratio * damping_ratio)),
      damping_(2.0 / (impedance * time_constant)),
      cfm_((1.0 - impedance) / impedance) {
  m_data.resize(6);
}

int SoftWeldConstraint::getIslandIdA() const { return island_of(m_bodyA); }

void SoftWeldConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                              btMultiBodyJacobianData& data,
                                              const btContactSolverInfo& info) {
  const btTransform link = link_world_transform(m_bodyA, m_linkA);
  const btVector3 pivot = link * pivot_in_link_;
  const btQuaternion frame = link.getRotation() * frame_in_link_;
  const btVector3 linear_error = pivot - target_position_;
  btQuaternion rotation_error = frame * target_orientation_.inverse();
  if (rotation_error.getW() < 0) rotation_error = -rotation_error;  // the short way round
  const btVector3 angular_error = rotation_error.getAxis() * rotation_error.getAngle();
  const btScalar dt = info.m_timeStep;
  const btVector3 zero(0, 0, 0);
  for (int i = 0; i < 6; ++i) {
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    init_row(row, this, i, data);
    btVector3 axis(0, 0, 0);
    axis[i % 3] = 1;
    const bool angular = i >= 3;
    const btScalar velocity =
        angular ? fillMultiBodyConstraint(row, data, nullptr, nullptr, axis, zero, pivot, pivot, 0, info,
                                          -kUnbounded, kUnbounded, true)
                : fillMultiBodyConstraint(row, data, nullptr, nullptr, zero, axis, pivot, pivot, 0, info,
                                          -kUnbounded, kUnbounded);
    const double error = angular ? angular_error[i % 3] : linear_error[i % 3];
    set_velocity_change(row, dt * (-damping_ * velocity - stiffness_ * error), cfm_);
  }
}

JointDamperConstraint::JointDamperConstraint(btMultiBody* body, std::vector<Joint> joints)
    : btMultiBodyConstraint(body, nullptr, joints.front().link, -1, static_cast<int>(joints.size()), false,
                            MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
      joints_(std::move(joints)) {
  finalizeMultiDof();
}

void JointDamperConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  for (std::size_t r = 0; r < joints_.size(); ++r) {
    const int row = static_cast<int>(r);
    btScalar* jac = jacobianA(row);
    for (int k = 0; k < m_jacSizeBoth; ++k) jac[k] = 0;
    jac[6 + m_bodyA->getLink(joints_[r].link).m_dofOffset] = 1;
  }
  m_numDofsFinalized = m_jacSizeBoth;
}

int JointDamperConstraint::getIslandIdA() const { return island_of(m_bodyA); }

void JointDamperConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                                 btMultiBodyJacobianData& data,
                                                 const btContactSolverInfo& info) {
  const btVector3 zero(0, 0, 0);
  const btScalar dt = info.m_timeStep;
  for (std::size_t r = 0; r < joints_.size(); ++r) {
    const int row_index = static_cast<int>(r);
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    init_row(row, this, row_index, data);
    const btScalar velocity = fillMultiBodyConstraint(row, data, jacobianA(row_index), nullptr, zero, zero,
                                                      zero, zero, 0, info, -kUnbounded, kUnbounded);
    // m_jacDiagABInv is the joint's effective inertia seen by this row.
    const double inertia = row.m_jacDiagABInv + joints_[r].armature;
    const double c_dt = joints_[r].damping * dt;
    set_velocity_change(row, -velocity * c_dt / (inertia + c_dt), 0);
  }
}

}  // namespace goalbench::physics::bullet
