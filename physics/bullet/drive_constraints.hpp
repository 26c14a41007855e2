// Constraint rows that give Bullet's Featherstone solver the drives MuJoCo models as soft
// constraints or implicit passive forces: a soft weld of a link to a moving target (the mocap
// weld), soft joint limits, and implicit joint damping with armature.
//
// Soft rows follow MuJoCo's semantics: the row's velocity at the end of the step is
// d v_ref + (1 - d) v_free, where v_ref = v0 + dt (-b v0 - k e) is the reference dynamics of the
// constraint error e from the step's start velocity v0, v_free the velocity without the row, and
// d the impedance. So a stiff force the row opposes (gravity, a servo) leaks in only by (1 - d).
#pragma once

#include "tree_dynamics.hpp"
#include "goalbench/physics/scene.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <optional>
#include <vector>

namespace goalbench::physics::bullet {

// The simulation island a multibody's solver rows belong to. Bullet solves rows per island and
// drops rows whose island is -1, which its own constraints report for a fixed (static) base.
int island_of(const btMultiBody* body);

// Rows of one multibody that need its velocities at the start of each physics step.
class StepStartRows : public btMultiBodyConstraint {
 public:
  StepStartRows(btMultiBody* body, int link, int rows, int type);
  // Call before each physics step.
  void capture_start_velocities();
  void finalizeMultiDof() override {}
  int getIslandIdA() const override { return island_of(m_bodyA); }
  int getIslandIdB() const override { return island_of(m_bodyA); }
  void debugDraw(btIDebugDraw*) override {}
  // This step's factorised tree, from the solver before it asks for the rows;
  // nullptr leaves M^-1 J^T to Bullet's articulated-body pass.
  void use_tree(const TreeDynamics* tree) { tree_ = tree; }

 protected:
  // Fills a row of this tree with Jacobian `jacobian`, its M^-1 J^T and its bounds; returns the
  // row's velocity without it. The caller sets the right-hand side and softness.
  btScalar fill_row(btMultiBodySolverConstraint& row, btMultiBodyJacobianData& data, const btScalar* jacobian,
                    btScalar lower, btScalar upper) const;
  // The row's velocity at the step's start, from the Jacobian filled into `row`.
  double start_velocity(const btMultiBodySolverConstraint& row, const btMultiBodyJacobianData& data) const;
  // Soft unilateral rows keeping a coordinate x (rate x_dot0 at the step's start) inside `range`,
  // on the side that is passed: Jacobian rows `first` (d x / d q) and `first + 1` (its negative).
  void add_limit_rows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data, const btContactSolverInfo& info,
                      int first, double x, double x_dot0, const std::array<double, 2>& range, const Softness& softness);
  std::vector<btScalar> start_qdot_;
  const TreeDynamics* tree_ = nullptr;
};

// Six rows (3 linear, 3 angular, world axes) pulling a point and frame of a link to a target.
class SoftWeldConstraint final : public StepStartRows {
 public:
  SoftWeldConstraint(btMultiBody* body, int link, const btVector3& pivot_in_link, const btQuaternion& frame_in_link,
                     const Softness& softness);

  void set_target(const btVector3& position, const btQuaternion& orientation) {
    target_position_ = position;
    target_orientation_ = orientation;
  }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;

 private:
  // The six rows' Jacobians at `pivot`, computed in one walk down the tree (Bullet would walk it
  // once per row).
  void fill_jacobians(const btVector3& pivot);

  btVector3 pivot_in_link_;
  btQuaternion frame_in_link_;
  std::vector<btScalar> jacobians_;  // 6 rows of 6 + dofs
  btVector3 target_position_{0, 0, 0};
  btQuaternion target_orientation_{0, 0, 0, 1};
  Softness softness_;
};

// Per 1-DoF joint: a passive row whose impulse is -c dt v1 - a (v1 - v0) (implicit-Euler damping
// c with the armature a added to the joint's inertia, stable for stiff damping on light links),
// a dry-friction row that holds the joint still with at most the friction-loss torque, and soft
// unilateral rows at its limits, active while a limit is passed.
class JointDrivesConstraint final : public StepStartRows {
 public:
  struct Joint {
    int link;  // Bullet link index
    double damping = 0;
    double armature = 0;
    double friction_loss = 0;
    std::optional<std::array<double, 2>> limits;
    Softness limit_softness;
  };
  JointDrivesConstraint(btMultiBody* body, std::vector<Joint> joints);

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;

 private:
  std::vector<Joint> joints_;
};

// Fixed tendons of one multibody: L = sum coef_i q_i kept in [lower, upper] by two soft
// unilateral rows per tendon, active while L is outside (MuJoCo's tendon limits).
class TendonLimitsConstraint final : public StepStartRows {
 public:
  struct Tendon {
    std::vector<std::pair<int, double>> terms;  // Bullet link, coefficient
    std::array<double, 2> range;
    Softness softness;
  };
  TendonLimitsConstraint(btMultiBody* body, std::vector<Tendon> tendons);

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;

 private:
  std::vector<Tendon> tendons_;
};

}  // namespace goalbench::physics::bullet
