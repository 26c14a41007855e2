// Bullet's multibody contact solver with the rows of the trees in StepTrees set up from their
// factorised inertia (tree_dynamics.hpp): M^-1 J^T in two sweeps over the row's link's ancestors,
// where Bullet makes a pass over the whole tree per row and side. Everything else about the rows
// is Bullet's: the same directions, softness, restitution, warm start and bounds.
#pragma once

#include "tree_dynamics.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

namespace goalbench::physics::bullet {

class ContactSolver final : public btMultiBodyConstraintSolver {
 public:
  explicit ContactSolver(const StepTrees& trees) : trees_(trees) {}

 protected:
  void convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) override;

 private:
  // Angular: spinning and rolling friction, a row on the relative angular velocity.
  enum class RowKind { Normal, Friction, Angular };
  // This step's factorised tree of `body`, or nullptr where Bullet's own passes serve it.
  const TreeDynamics* tree_of(const btMultiBody* body) const { return trees_.find(body); }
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

  const StepTrees& trees_;
};

}  // namespace goalbench::physics::bullet
