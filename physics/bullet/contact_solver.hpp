// Bullet's multibody contact solver with the contact rows' M^-1 J^T from one factorisation of each
// tree's joint-space inertia per physics step.
//
// Bullet sets up every contact row (normal, two friction, spinning) with
// btMultiBody::calcAccelerationDeltasMultiDof: an articulated-body pass over the whole tree per
// row and per side. On the 24-joint hand, with contacts between two fingers of the one tree, that
// was a quarter of the step. Here the tree's mass matrix is built once per step (composite rigid
// bodies) and factorised with the tree's own sparsity (L^T L, Featherstone's RBDA §6.5), so a row
// costs two sweeps over its links' ancestors. Everything else about the rows is Bullet's: the
// same directions, softness, restitution, warm start and bounds.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <utility>
#include <vector>

namespace goalbench::physics::bullet {

// The joint axes and joint-space inertia of a fixed-base tree of one-dof joints at its links'
// current frames.
class TreeInertia {
 public:
  // Whether the factorisation covers `body` (else its rows take Bullet's own path).
  static bool applies(const btMultiBody& body);
  // Builds and factorises M at the links' cached world transforms (current within a step).
  void factorise(const btMultiBody& body);
  // out = M^-1 force, in Bullet's layout: 6 base entries (0 for the fixed base), then the joints'.
  void solve(const btScalar* force, btScalar* out) const;
  // The Jacobian of the row angular . omega + linear . v(point) of `link`, in the same layout (as
  // btMultiBody::fillConstraintJacobianMultiDof, in a walk over the link's ancestors only).
  void jacobian(int link, const btVector3& point, const btVector3& angular, const btVector3& linear,
                btScalar* out) const;

 private:
  // A subtree's mass, centre of mass and rotational inertia about it, in world axes.
  struct Composite {
    btScalar mass;
    btVector3 com;
    btMatrix3x3 inertia;
    void add(const Composite& other);

   private:
    static btMatrix3x3 shifted(btScalar m, const btVector3& d);
  };

  int n_ = 0;
  std::vector<int> parent_;    // each joint's parent joint, -1 at the base
  std::vector<int> offset_;    // each joint's place in the velocity vector, after the 6 base entries
  std::vector<btScalar> l_;    // L, n x n, only each row's ancestors and diagonal used
  std::vector<btScalar> inverse_diagonal_;
  // Each joint's motion as a velocity field v(x) = b + a x (x - c) about its link's centre of mass c.
  std::vector<btVector3> a_, b_, c_;
  std::vector<Composite> subtree_;
  mutable std::vector<btScalar> scratch_;
};

class ContactSolver final : public btMultiBodyConstraintSolver {
 protected:
  void convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) override;

 private:
  enum class RowKind { Normal, Friction, Spinning };
  // The factorised inertia of `body` for this step, or nullptr where Bullet's path applies.
  const TreeInertia* inertia_of(btMultiBody* body);
  bool takes_fast_path(const btPersistentManifold& manifold);
  void convert_link_contact(btPersistentManifold* manifold, const btContactSolverInfo& info);
  btMultiBodySolverConstraint& add_row(btMultiBodyConstraintArray& rows, RowKind kind, const btVector3& direction,
                                       btPersistentManifold* manifold, btManifoldPoint& point, int friction_index,
                                       btScalar friction, const btContactSolverInfo& info);
  // Jacobian, M^-1 J^T and the row's velocity on one side; returns J M^-1 J^T of that side.
  btScalar setup_side(btMultiBodySolverConstraint& row, RowKind kind, bool side_a, const btVector3& direction,
                      const btManifoldPoint& point, const btContactSolverInfo& info, btScalar& velocity);
  // Applies `impulse` along the row: to one side's tree, or to both sides.
  void apply_to_tree(const btMultiBodySolverConstraint& row, bool side_a, btScalar impulse);
  void warm_start(btMultiBodySolverConstraint& row, btScalar impulse);
  void convert_constraint_rows(const btContactSolverInfo& info);

  std::vector<std::pair<const btMultiBody*, TreeInertia>> inertias_;  // this step's, by body
  int inertias_used_ = 0;
};

}  // namespace goalbench::physics::bullet
