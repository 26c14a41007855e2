// Bullet's multibody contact solver with the rows of the trees in StepTrees set up from their
// factorised inertia (tree_dynamics.hpp): M^-1 J^T in two sweeps over the row's link's ancestors,
// where Bullet makes a pass over the whole tree per row and side.
// A contact under Bullet's law has Bullet's rows: the same directions, softness, restitution, warm
// start and bounds. A contact under MuJoCo's law (ContactLaws says which) has rows that follow
// MuJoCo's soft constraints (mj_makeImpedance, mj_referenceConstraint): contact_solver_soft.cpp.
// The iterations are Bullet's, each row's velocity product taken over its Jacobian's nonzero
// entries only (contact_solver_sweeps.cpp): Bullet's go over all of a tree's dofs and six more.
#pragma once

#include "tree_dynamics.hpp"
#include "goalbench/physics/scene.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <array>
#include <optional>
#include <vector>

namespace goalbench::physics::bullet {

// MuJoCo's soft-constraint parameters of one contact: the pair's mixed softness and the sum of its
// two bodies' translational inverse weights at the model's zero pose (MuJoCo's body_invweight0,
// 1/kg; 0 for a static side), which MuJoCo's regulariser scales (its diagApprox).
struct SoftContact {
  ContactSoftness softness;
  double inverse_weight = 0;
};

// What the world tells the solver about its contacts.
class ContactLaws {
 public:
  // The pair's MuJoCo soft-constraint parameters, or nothing for Bullet's own rows.
  virtual std::optional<SoftContact> soft(const btCollisionObject* a, const btCollisionObject* b) const = 0;
  // MuJoCo's pyramidal friction cone (else its elliptic one).
  virtual bool pyramidal() const = 0;
  // The most contact points MuJoCo's collider makes between the two shapes of this manifold (one
  // for a pair it collides by MPR, two for a capsule on a capsule or a box, up to eight for boxes
  // and planes): MuJoCo's contacts are as stiff together as they are many, and Bullet's manifold
  // gathers up to four points for any pair.
  virtual int mujoco_points(const btPersistentManifold& manifold) const = 0;

 protected:
  ~ContactLaws() = default;
};

// Every tree's and rigid body's velocities at the start of the physics step, before servo
// torques, damping and gravity act: MuJoCo's reference accelerations are taken at them.
class StepStartVelocities {
 public:
  void clear() {
    trees_used_ = 0;
    bodies_.clear();
  }
  void capture(const btMultiBody* body);
  void capture(const btRigidBody* body) { bodies_.push_back({body, {body->getLinearVelocity(), body->getAngularVelocity()}}); }
  // 6 + dofs entries in Bullet's layout, or nullptr for a tree not captured.
  const btScalar* of(const btMultiBody* body) const;
  // (linear, angular), or nullptr for a body not captured.
  const std::pair<btVector3, btVector3>* of(const btRigidBody* body) const;

 private:
  struct Body {
    const btRigidBody* body;
    std::pair<btVector3, btVector3> velocity;
  };
  std::vector<std::pair<const btMultiBody*, std::vector<btScalar>>> trees_;
  int trees_used_ = 0;
  std::vector<Body> bodies_;
};

class ContactSolver final : public btMultiBodyConstraintSolver {
 public:
  ContactSolver(const StepTrees& trees, const StepStartVelocities& start) : trees_(trees), start_(start) {}
  // The world's contact laws (none: Bullet's rows for every contact).
  void set_contact_laws(const ContactLaws* laws) { laws_ = laws; }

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
  // MuJoCo's law for one row: the regulariser R (added to J M^-1 J^T), and the reference
  // acceleration -damping v0 - stiffness (distance) from the row's velocity v0 at the step's start.
  struct SoftRow {
    double regulariser = 0;
    double damping = 0;
    double stiffness = 0;  // K imp, normal rows only
  };
  struct SoftRows {
    SoftRow normal, sliding, spinning, rolling;
  };
  // MuJoCo's impedance of a contact point and what follows from it (contact_solver_soft.cpp).
  struct Impedance {
    double impedance, stiffness, damping;
    double regulariser;  // (1 - d) / d times the inverse weights: R of a frictionless contact
  };
  static Impedance impedance_of(const SoftContact& contact, const btManifoldPoint& point, btScalar dt);
  static SoftRows elliptic_rows(const SoftContact& contact, const btManifoldPoint& point, btScalar dt);
  void convert_pyramid(btPersistentManifold* manifold, btManifoldPoint& point, const SoftContact& contact,
                       const btContactSolverInfo& info);
  btMultiBodySolverConstraint& add_edge(const btVector3& linear, const btVector3& angular, btPersistentManifold* manifold,
                                        btManifoldPoint& point, double regulariser, const SoftRow& law,
                                        const btContactSolverInfo& info);
  btScalar setup_edge_side(btMultiBodySolverConstraint& row, bool side_a, const btVector3& linear,
                           const btVector3& angular, const btManifoldPoint& point, const btContactSolverInfo& info,
                           btScalar& velocity, double& start);
  // The edges' forces back onto their points: the normal impulse and the two sliding ones, for
  // contacts() and the next physics step's warm start.
  void write_back_pyramids();
  // A contact's rows: Bullet's (convertMultiBodyContact's) without `soft`, MuJoCo's law with it.
  void convert_contact(btPersistentManifold* manifold, const btContactSolverInfo& info, const SoftContact* soft);
  // Under MuJoCo's law a manifold's rows come from as many of its points as MuJoCo would make, the
  // deepest: the points left out, by index.
  void leave_out_points(const btPersistentManifold& manifold);
  std::array<bool, 4> left_out_{};
  btMultiBodySolverConstraint& add_row(btMultiBodyConstraintArray& rows, RowKind kind, const btVector3& direction,
                                       btPersistentManifold* manifold, btManifoldPoint& point, int friction_index,
                                       btScalar friction, const btContactSolverInfo& info, const SoftRow* soft);
  // Jacobian, M^-1 J^T and the row's velocity on one side (now and, with `start`, at the step's
  // start); returns J M^-1 J^T of that side.
  btScalar setup_side(btMultiBodySolverConstraint& row, RowKind kind, bool side_a, const btVector3& direction,
                      const btManifoldPoint& point, const btContactSolverInfo& info, btScalar& velocity,
                      double* start);
  // A new row of `rows` for a contact point: its bodies, links and solver bodies, its point.
  btMultiBodySolverConstraint& start_contact_row(btMultiBodyConstraintArray& rows, btPersistentManifold* manifold,
                                                 btManifoldPoint& cp, int friction_index, btScalar dt);
  // One tree side of a row: its slots in the solver's buffers, its Jacobian (angular . omega +
  // linear . v(point) of `link`) and M^-1 J^T, from this step's factorised tree or Bullet's passes.
  // Returns the Jacobian; M^-1 J^T is at the same offset of m_deltaVelocitiesUnitImpulse.
  btScalar* fill_tree_side(btMultiBodySolverConstraint& row, bool side_a, btMultiBody* body, int link,
                           const btVector3& point, const btVector3& angular, const btVector3& linear);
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
  enum RowArray { NonContact, NormalContact, FrictionContact, TorsionalFriction, SpinningFriction, PyramidEdges, kRowArrays };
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
  const StepStartVelocities& start_;
  const ContactLaws* laws_ = nullptr;
  // MuJoCo's pyramid edges of this solve, and the points they belong to.
  btMultiBodyConstraintArray edges_;
  struct PyramidPoint {
    btManifoldPoint* point;
    int first;  // its first edge; the sliding pairs first, along t1 then t2
    int count;  // 2 (dim - 1), or 1: the normal alone
    btScalar sliding;
    btVector3 t1, t2;
  };
  std::vector<PyramidPoint> pyramids_;
  std::vector<int> nonzeros_;
  std::vector<const btMultiBody*> handed_over_;  // scratch of solveGroupCacheFriendlyFinish
  std::array<std::vector<RowSparsity>, kRowArrays> sparsity_;
};

}  // namespace goalbench::physics::bullet
