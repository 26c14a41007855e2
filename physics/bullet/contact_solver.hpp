// Bullet's multibody contact solver with the rows of the trees in StepTrees set up from their
// factorised inertia (tree_dynamics.hpp): M^-1 J^T in two sweeps over the row's link's ancestors,
// where Bullet makes a pass over the whole tree per row and side. Everything else about the rows
// is Bullet's: the same directions, softness, restitution, warm start and bounds.
// The iterations are Bullet's too, each row's velocity product taken over its Jacobian's nonzero
// entries only (contact_solver_sweeps.cpp): Bullet's go over all of a tree's dofs and six more.
#pragma once

#include "tree_dynamics.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <array>
#include <vector>

namespace goalbench::physics::bullet {

class ContactSolver final : public btMultiBodyConstraintSolver {
 public:
  explicit ContactSolver(const StepTrees& trees) : trees_(trees) {}

 protected:
  void convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) override;
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                         const btContactSolverInfo& info) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info, btIDebugDraw* debug) override;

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
  // Applies `impulse` along the row to one side's tree (to the solver's velocity changes, which
  // reach the tree when the solve finishes).
  void apply_to_tree(const btMultiBodySolverConstraint& row, bool side_a, btScalar impulse);
  void warm_start(btMultiBodySolverConstraint& row, btScalar impulse);
  void convert_constraint_rows(const btContactSolverInfo& info);

  // Where one side of a row acts on a tree: the offsets of its Jacobian's nonzero entries (a range
  // of nonzeros_) and the range of offsets where its M^-1 J^T is nonzero.
  struct RowSide {
    int nonzeros_begin = 0, nonzeros_end = 0;
    int apply_begin = 0, apply_end = 0;
  };
  struct RowSparsity {
    RowSide a, b;
  };
  enum RowArray { NonContact, NormalContact, FrictionContact, TorsionalFriction, SpinningFriction, kRowArrays };
  btMultiBodyConstraintArray& rows(RowArray which);
  // After the rows are set up, once per solve.
  void find_row_sparsity();
  RowSide side_sparsity(const btMultiBodySolverConstraint& row, bool side_a);
  // Bullet's resolveSingleConstraintRowGeneric and resolveConeFrictionConstraintRows, over the nonzeros.
  btScalar resolve_row(btMultiBodySolverConstraint& row, const RowSparsity& sparsity);
  btScalar resolve_cone_rows(btMultiBodySolverConstraint& first, const RowSparsity& first_sparsity,
                             btMultiBodySolverConstraint& second, const RowSparsity& second_sparsity);
  // Bullet's change of the row's impulse towards its target, before its bounds.
  btScalar unbounded_change(const btMultiBodySolverConstraint& row, const RowSparsity& sparsity);
  btScalar side_velocity_change(const btMultiBodySolverConstraint& row, bool side_a, const RowSide& side);
  void apply_side(const btMultiBodySolverConstraint& row, bool side_a, const RowSide& side, btScalar impulse);
  void apply_row(const btMultiBodySolverConstraint& row, const RowSparsity& sparsity, btScalar impulse);

  const StepTrees& trees_;
  std::vector<int> nonzeros_;
  std::vector<const btMultiBody*> handed_over_;  // scratch of solveGroupCacheFriendlyFinish
  std::array<std::vector<RowSparsity>, kRowArrays> sparsity_;
};

}  // namespace goalbench::physics::bullet
