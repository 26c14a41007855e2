// Constraint rows that give Bullet's Featherstone solver the drives MuJoCo models as soft
// constraints or implicit passive forces: a soft weld of a link to a moving target (the mocap
// weld) and implicit viscous joint damping (stable for stiff damping on light links).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

namespace goalbench::physics::bullet {

// Six rows (3 linear, 3 angular, world axes) pulling a point and frame of a link towards a target.
// Each row asks for the velocity change dt * (-b v - k e) with b = 2 / (d tc), k = 1 / (d^2 tc^2 r^2)
// regularised by cfm = (1 - d) / d: MuJoCo's reference acceleration for solref (tc, r), impedance d.
class SoftWeldConstraint : public btMultiBodyConstraint {
 public:
  SoftWeldConstraint(btMultiBody* body, int link, const btVector3& pivot_in_link,
                     const btQuaternion& frame_in_link, double time_constant, double damping_ratio,
                     double impedance);

  void set_target(const btVector3& position, const btQuaternion& orientation) {
    target_position_ = position;
    target_orientation_ = orientation;
  }

  void finalizeMultiDof() override {}
  int getIslandIdA() const override;
  int getIslandIdB() const override { return -1; }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

 private:
  btVector3 pivot_in_link_;
  btQuaternion frame_in_link_;
  btVector3 target_position_{0, 0, 0};
  btQuaternion target_orientation_{0, 0, 0, 1};
  double stiffness_, damping_, cfm_;
};

// One row per damped 1-DoF joint: the velocity after the step is v (m + a) / (m + a + c dt), the
// implicit-Euler solution of (m + a) dv/dt = -c v for the joint's effective inertia m and armature a.
class JointDamperConstraint : public btMultiBodyConstraint {
 public:
  struct Joint {
    int link;      // Bullet link index
    double damping;
    double armature;
  };
  JointDamperConstraint(btMultiBody* body, std::vector<Joint> joints);

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override { return -1; }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

 private:
  std::vector<Joint> joints_;
};

}  // namespace goalbench::physics::bullet
