// Damped least-squares inverse kinematics on an articulation's geometric Jacobian, from the
// description alone (the same joint origins and axes the backends step). Used by the Panda tasks
// the way panda-gym uses pybullet's calculateInverseKinematics: joint targets for an end-effector
// position with the gripper pointing down.
#pragma once

#include "goalbench/physics/scene.hpp"

#include <Eigen/Core>

#include <vector>

namespace goalbench::tasks::panda {

struct IkOptions {
  double damping = 0.05;          // lambda of (J J^T + lambda^2 I)^-1
  int max_iterations = 20;
  double tolerance = 1e-5;        // stop when the 6-D error (m and rad) is below this
  double orientation_weight = 0.5;  // rad of orientation error count as this many metres
  // A redundant arm (7 joints for 6 constraints) can drift along its self-motion when its servos
  // saturate; each solve also moves q this fraction of the way to `rest` inside the null
  // space of the task, on the first iteration of each solve (it changes nothing the end effector
  // does, to first order; the iterations after it remove the rest). Empty rest: no pull.
  Eigen::VectorXd rest;
  double rest_gain = 0.05;
};

struct IkResult {
  Eigen::VectorXd q;              // one value per chain joint, within the joint limits
  double position_error = 0.0;    // m, at q
  double orientation_error = 0.0; // rad, at q
  int iterations = 0;
};

class DlsIk {
 public:
  // The chain: every moving joint between the root and `end_link` (all must be revolute or
  // prismatic). Throws std::invalid_argument if `end_link` is out of range.
  DlsIk(physics::Articulation articulation, int end_link, IkOptions options = {});

  // Link indices of the chain's joints, root first.
  const std::vector<int>& joints() const { return joints_; }
  // World pose of the end link with the chain at q (other joints at 0).
  physics::Pose end_pose(const Eigen::VectorXd& q) const;
  // 6 x n: linear velocity of the end link's origin, then angular velocity, per unit joint rate.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Eigen::VectorXd& q) const;
  // Joint values that bring the end link to `target` (position and orientation), starting from
  // `seed` (the current joints: the solution stays near them).
  IkResult solve(const physics::Pose& target, const Eigen::VectorXd& seed) const;
  // The generalised gravity force on each chain joint at q (joints off the chain at 0), from the
  // masses and centres of mass of every link the joint carries: tau = sum_l m_l (a x (c_l - p))·g.
  // A position servo that should hold q exactly against gravity aims at q + tau / kp.
  Eigen::VectorXd gravity_torques(const Eigen::VectorXd& q, const physics::Vec3& gravity) const;

 private:
  void poses(const Eigen::VectorXd& q, std::vector<physics::Pose>& out) const;

  physics::Articulation articulation_;
  int end_link_;
  IkOptions options_;
  std::vector<int> joints_;        // chain joints (link indices)
  std::vector<int> chain_index_;   // per link: index into joints_, or -1
  mutable std::vector<physics::Pose> scratch_;
};

}  // namespace goalbench::tasks::panda
