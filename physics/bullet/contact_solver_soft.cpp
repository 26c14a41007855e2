// MuJoCo's soft contacts in the Bullet backend's solver (ContactLaw::MuJoCo), after MuJoCo's
// engine_core_constraint.c (mj_diagApprox, getimpedance, mj_makeImpedance) and
// mj_referenceConstraint. A contact row's force f solves (A + R) f = aref - a0: A = J M^-1 J^T,
// a0 the row's acceleration without contacts, aref = -B v - K d r with v the row's velocity at the
// step's start and r the signed distance, d the impedance, K = 1 / (dmax^2 tc^2 zeta^2),
// B = 2 / (dmax tc), R = (1 - d) / d times MuJoCo's diagApprox. At the velocity level of Bullet's
// rows (impulse f dt, semi-implicit Euler v = v_start + dt a) the row's final velocity v solves
// (A + R) f dt = v_start + dt aref - v_free, which is what the rows here are set up for.
#include "contact_solver.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace goalbench::physics::bullet {
namespace {

constexpr double kMinImpedance = 0.0001, kMaxImpedance = 0.9999;  // MuJoCo's mjMINIMP, mjMAXIMP
constexpr double kMinValue = 1e-15;                                 // mjMINVAL
constexpr double kMinFriction = 1e-5;                               // mjMINMU

double squared(double v) { return v * v; }

}  // namespace

ContactSolver::Impedance ContactSolver::impedance_of(const SoftContact& contact, const btManifoldPoint& cp, btScalar dt) {
  const ContactSoftness& s = contact.softness;
  const double d0 = std::clamp(s.impedance_min, kMinImpedance, kMaxImpedance);
  const double dmax = std::clamp(s.impedance_max, kMinImpedance, kMaxImpedance);
  const double midpoint = std::clamp(s.midpoint, kMinImpedance, kMaxImpedance);
  const double power = std::max(1.0, s.power);
  // getimpedance: from d0 at no penetration to dmax at `width`, along two power arcs (no margin).
  double impedance = dmax;
  const double x = std::max<double>(0, -cp.getDistance()) / std::max(s.width, kMinValue);
  if (d0 == dmax || s.width <= kMinValue) {
    impedance = (d0 + dmax) / 2;
  } else if (x < 1) {
    double y = x;
    if (power != 1 && x <= midpoint)
      y = std::pow(x, power) / std::pow(midpoint, power - 1);
    else if (power != 1)
      y = 1 - std::pow(1 - x, power) / std::pow(1 - midpoint, power - 1);
    impedance = d0 + y * (dmax - d0);
  }
  const double tc = std::max<double>(s.time_constant, 2 * dt);  // MuJoCo's integrator safety (refsafe)
  Impedance out;
  out.impedance = impedance;
  out.stiffness = 1 / std::max(kMinValue, dmax * dmax * tc * tc * s.damping_ratio * s.damping_ratio);
  out.damping = 2 / std::max(kMinValue, dmax * tc);
  out.regulariser = std::max(kMinValue, (1 - impedance) / impedance * contact.inverse_weight);
  return out;
}

// The elliptic cone's rows on the normal and tangent axes: R on the normal and the sliding axes
// (R / impratio, impratio 1), R mu^2 / mu_j^2 on the torsional and rolling ones; MuJoCo's elliptic
// friction rows have no stiffness.
ContactSolver::SoftRows ContactSolver::elliptic_rows(const SoftContact& contact, const btManifoldPoint& cp, btScalar dt) {
  const Impedance imp = impedance_of(contact, cp, dt);
  SoftRows rows;
  for (SoftRow* row : {&rows.normal, &rows.sliding, &rows.spinning, &rows.rolling}) {
    row->damping = imp.damping;
    row->regulariser = imp.regulariser;
  }
  rows.normal.stiffness = imp.stiffness * imp.impedance;
  const double mu = std::max<double>(kMinFriction, cp.m_combinedFriction);
  rows.spinning.regulariser *= mu * mu / squared(std::max<double>(kMinFriction, cp.m_combinedSpinningFriction));
  rows.rolling.regulariser *= mu * mu / squared(std::max<double>(kMinFriction, cp.m_combinedRollingFriction));
  return rows;
}

// MuJoCo's pyramid (mj_instantiateContact): 2 (dim - 1) edge rows J_n +- mu_j J_j, each a force
// >= 0 with the contact's reference -B v_edge - K d r, all with R_py = 2 mu^2 R_0, R_0 being the
// first edge's, (1 - d) / d tran (1 + mu^2) (mj_diagApprox, mj_makeImpedance; impratio 1). The
// frame is MuJoCo's (mju_makeFrame: t1 from world y, or from z when the normal is near y,
// t2 = n x t1); the edges go along t1, t2 (sliding), the normal (torsional, condim 4) and t1, t2
// again (rolling, condim 6), + before -. A frictionless pair (condim 1) has the normal alone, with
// R. A point not yet touching has no MuJoCo row: one along the normal keeps its gap from closing
// past zero within the step.
void ContactSolver::convert_pyramid(btPersistentManifold* manifold, btManifoldPoint& cp, const SoftContact& contact,
                                    const btContactSolverInfo& info) {
  const Impedance imp = impedance_of(contact, cp, info.m_timeStep);
  const btVector3& n = cp.m_normalWorldOnB;
  btVector3 t1 = std::abs(n.y()) < 0.5 ? btVector3(0, 1, 0) : btVector3(0, 0, 1);
  t1 = (t1 - n * n.dot(t1)).normalized();
  const btVector3 t2 = n.cross(t1);
  const btVector3 zero(0, 0, 0);
  SoftRow law{imp.regulariser, imp.damping, imp.stiffness * imp.impedance};
  PyramidPoint record{&cp, edges_.size(), 0, 0, t1, t2};
  const bool touching = cp.getDistance() + info.m_linearSlop <= 0;
  const double sliding = cp.m_combinedFriction;
  if (!touching || sliding <= 0) {
    add_edge(n, zero, manifold, cp, law.regulariser, law, info);
  } else {
    const double mu = std::max(kMinFriction, sliding);
    const double spinning = cp.m_combinedSpinningFriction, rolling = cp.m_combinedRollingFriction;
    const double r_pyramid = 2 * mu * mu * imp.regulariser * (1 + mu * mu);
    record.sliding = btScalar(mu);
    for (const btVector3& t : {t1, t2})
      for (const double sign : {1.0, -1.0}) add_edge(n + t * btScalar(sign * mu), zero, manifold, cp, r_pyramid, law, info);
    if (spinning > 0)
      for (const double sign : {1.0, -1.0}) add_edge(n, n * btScalar(sign * spinning), manifold, cp, r_pyramid, law, info);
    if (rolling > 0)
      for (const btVector3& t : {t1, t2})
        for (const double sign : {1.0, -1.0}) add_edge(n, t * btScalar(sign * rolling), manifold, cp, r_pyramid, law, info);
  }
  record.count = edges_.size() - record.first;
  // Warm start from the point's last forces (write_back_pyramids), split as the regulariser splits
  // them (evenly over the pairs, then each pair by its tangential force), as Bullet scales its
  // normal rows' last impulses.
  const btScalar last = cp.m_appliedImpulse;
  if ((info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) && last > 0) {
    const int pairs = std::max(1, record.count / 2);
    for (int e = 0; e < record.count; ++e) {
      btScalar share = record.count == 1 ? last : last / btScalar(pairs);
      if (record.count > 1 && e < 4) {
        const btScalar tangential = (e < 2 ? cp.m_appliedImpulseLateral1 : cp.m_appliedImpulseLateral2) / record.sliding;
        share += e % 2 == 0 ? tangential : -tangential;
      }
      if (record.count > 1) share /= 2;
      const btScalar impulse = std::max<btScalar>(0, share * info.m_articulatedWarmstartingFactor);
      if (impulse > 0) warm_start(edges_[record.first + e], impulse);
    }
  }
  pyramids_.push_back(record);
}

btMultiBodySolverConstraint& ContactSolver::add_edge(const btVector3& linear, const btVector3& angular,
                                                      btPersistentManifold* manifold, btManifoldPoint& cp,
                                                      double regulariser, const SoftRow& law,
                                                      const btContactSolverInfo& info) {
  const btScalar dt = info.m_timeStep;
  btMultiBodySolverConstraint& row = start_contact_row(edges_, manifold, cp, -1, dt);

  btScalar velocity = 0;
  double start = 0;
  const btScalar inverse_inertia = setup_edge_side(row, true, linear, angular, cp, info, velocity, start) +
                                   setup_edge_side(row, false, linear, angular, cp, info, velocity, start);
  const btScalar denom = inverse_inertia + btScalar(regulariser);
  row.m_jacDiagABInv = denom > SIMD_EPSILON ? info.m_sor / denom : 0;
  row.m_friction = 0;
  const btScalar distance = cp.getDistance() + info.m_linearSlop;
  const btScalar target = distance > 0 ? -distance / dt
                                       : btScalar(start + dt * (-law.damping * start - law.stiffness * distance));
  row.m_rhs = (target - velocity) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = btScalar(regulariser) * row.m_jacDiagABInv;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  row.m_lowerLimit = 0;
  row.m_upperLimit = 1e10f;
  return row;
}

// One side of an edge row: angular . omega + linear . v(point), as setup_side for a contact row.
btScalar ContactSolver::setup_edge_side(btMultiBodySolverConstraint& row, bool side_a, const btVector3& linear_in,
                                        const btVector3& angular_in, const btManifoldPoint& cp,
                                        const btContactSolverInfo& info, btScalar& velocity, double& start) {
  const btVector3 linear = side_a ? linear_in : -linear_in;
  const btVector3 angular = side_a ? angular_in : -angular_in;
  const btVector3& point = side_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  btVector3& torque_axis = side_a ? row.m_relpos1CrossNormal : row.m_relpos2CrossNormal;
  (side_a ? row.m_contactNormal1 : row.m_contactNormal2) = linear;

  if (btMultiBody* body = side_a ? row.m_multiBodyA : row.m_multiBodyB) {
    const int link = side_a ? row.m_linkA : row.m_linkB;
    const btVector3 origin = link < 0 ? body->getBasePos() : body->getLink(link).m_cachedWorldTransform.getOrigin();
    torque_axis = (point - origin).cross(linear) + angular;
    const int ndof = body->getNumDofs() + 6;
    const btScalar* jacobian = fill_tree_side(row, side_a, body, link, point, angular, linear);
    const btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[side_a ? row.m_jacAindex : row.m_jacBindex];
    const btScalar* qdot = body->getVelocityVector();
    const btScalar* qdot0 = start_.of(body);
    if (qdot0 == nullptr) throw std::logic_error("bullet: a tree's velocities at the step's start were not captured");
    btScalar inverse_inertia = 0;
    for (int i = 0; i < ndof; ++i) {
      inverse_inertia += jacobian[i] * delta[i];
      velocity += qdot[i] * jacobian[i];
      start += qdot0[i] * jacobian[i];
    }
    return inverse_inertia;
  }

  btSolverBody& solver_body = m_tmpSolverBodyPool[side_a ? row.m_solverBodyIdA : row.m_solverBodyIdB];
  const btRigidBody* rb = solver_body.m_originalBody;
  const btVector3 rel_pos = point - solver_body.getWorldTransform().getOrigin();
  torque_axis = rel_pos.cross(linear) + angular;
  btVector3& angular_component = side_a ? row.m_angularComponentA : row.m_angularComponentB;
  angular_component = rb ? rb->getInvInertiaTensorWorld() * torque_axis * rb->getAngularFactor() : btVector3(0, 0, 0);
  if (!rb || rb->getInvMass() == 0) return 0;
  // The velocity at the step's end without contacts, as Bullet takes it for its rows.
  const btScalar dt = info.m_timeStep;
  velocity += linear.dot(rb->getLinearVelocity() + rb->getTotalForce() * rb->getInvMass() * dt) +
              torque_axis.dot(rb->getAngularVelocity() + rb->getTotalTorque() * rb->getInvInertiaTensorWorld() * dt);
  const auto* v0 = start_.of(rb);
  if (v0 == nullptr) throw std::logic_error("bullet: a body's velocities at the step's start were not captured");
  start += linear.dot(v0->first) + torque_axis.dot(v0->second);
  return rb->getInvMass() * linear.length2() + angular_component.dot(torque_axis);
}

void ContactSolver::write_back_pyramids() {
  for (const PyramidPoint& p : pyramids_) {
    const btMultiBodySolverConstraint* edge = &edges_[p.first];
    btScalar normal = 0;
    for (int e = 0; e < p.count; ++e) normal += btScalar(edge[e].m_appliedImpulse);
    p.point->m_appliedImpulse = normal;
    const bool sliding = p.count >= 4;
    p.point->m_appliedImpulseLateral1 = sliding ? p.sliding * btScalar(edge[0].m_appliedImpulse - edge[1].m_appliedImpulse) : 0;
    p.point->m_appliedImpulseLateral2 = sliding ? p.sliding * btScalar(edge[2].m_appliedImpulse - edge[3].m_appliedImpulse) : 0;
    p.point->m_lateralFrictionDir1 = p.t1;
    p.point->m_lateralFrictionDir2 = p.t2;
  }
}

}  // namespace goalbench::physics::bullet
