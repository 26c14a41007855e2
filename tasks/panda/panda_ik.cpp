#include "panda_ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace goalbench::tasks::panda {

using physics::JointType;
using physics::Pose;
using physics::Quat;
using physics::Vec3;

DlsIk::DlsIk(physics::Articulation articulation, int end_link, IkOptions options)
    : articulation_(std::move(articulation)), end_link_(end_link), options_(options) {
  const int n = static_cast<int>(articulation_.links.size());
  if (end_link < 0 || end_link >= n)
    throw std::invalid_argument("ik: end link " + std::to_string(end_link) + " is not a link of '" +
                                articulation_.name + "' (" + std::to_string(n) + " links)");
  for (int i = end_link; i > 0; i = articulation_.links[i].parent)
    if (articulation_.links[i].joint.type != JointType::Fixed) joints_.push_back(i);
  std::reverse(joints_.begin(), joints_.end());
  chain_index_.assign(n, -1);
  for (std::size_t k = 0; k < joints_.size(); ++k) chain_index_[joints_[k]] = static_cast<int>(k);
  scratch_.resize(n);
}

void DlsIk::poses(const Eigen::VectorXd& q, std::vector<Pose>& out) const {
  const auto& links = articulation_.links;
  out[0] = articulation_.base_pose;
  for (std::size_t i = 1; i < links.size(); ++i) {
    const physics::Joint& joint = links[i].joint;
    const int k = chain_index_[i];
    Pose motion;
    if (k >= 0) {
      if (joint.type == JointType::Revolute) motion.orientation = Quat(Eigen::AngleAxisd(q[k], joint.axis));
      else motion.position = q[k] * joint.axis;
    }
    out[i] = out[links[i].parent] * joint.origin * motion;
  }
}

Pose DlsIk::end_pose(const Eigen::VectorXd& q) const {
  poses(q, scratch_);
  return scratch_[end_link_];
}

Eigen::Matrix<double, 6, Eigen::Dynamic> DlsIk::jacobian(const Eigen::VectorXd& q) const {
  poses(q, scratch_);
  const Vec3 end = scratch_[end_link_].position;
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, joints_.size());
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const int link = joints_[k];
    const Pose& frame = scratch_[link];
    const Vec3 axis = frame.orientation * articulation_.links[link].joint.axis;
    if (articulation_.links[link].joint.type == JointType::Revolute) {
      j.col(k) << axis.cross(end - frame.position), axis;
    } else {
      j.col(k) << axis, Vec3::Zero();
    }
  }
  return j;
}

Eigen::VectorXd DlsIk::gravity_torques(const Eigen::VectorXd& q, const Vec3& gravity) const {
  poses(q, scratch_);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(joints_.size());
  const auto& links = articulation_.links;
  for (std::size_t l = 0; l < links.size(); ++l) {
    const double m = links[l].inertial.mass;
    if (m <= 0) continue;
    const Vec3 com = scratch_[l].apply(links[l].inertial.com);
    const Vec3 force = m * gravity;
    for (int i = static_cast<int>(l); i > 0; i = links[i].parent) {
      const int k = chain_index_[i];
      if (k < 0) continue;
      const Pose& frame = scratch_[i];
      const Vec3 axis = frame.orientation * links[i].joint.axis;
      tau[k] += links[i].joint.type == JointType::Revolute ? axis.cross(com - frame.position).dot(force) : axis.dot(force);
    }
  }
  return tau;
}

IkResult DlsIk::solve(const Pose& target, const Eigen::VectorXd& seed) const {
  const int n = static_cast<int>(joints_.size());
  if (options_.rest.size() != 0 && options_.rest.size() != n)
    throw std::invalid_argument("ik: the rest pose has " + std::to_string(options_.rest.size()) + " values, the chain " +
                                std::to_string(n) + " joints");
  if (seed.size() != n)
    throw std::invalid_argument("ik: the seed has " + std::to_string(seed.size()) + " values, the chain " +
                                std::to_string(n) + " joints");
  IkResult r;
  r.q = seed;
  const double w = options_.orientation_weight;
  const double lambda2 = options_.damping * options_.damping;
  Eigen::Matrix<double, 6, 1> e;
  for (;;) {
    const Eigen::Matrix<double, 6, Eigen::Dynamic> j = jacobian(r.q);  // also leaves the poses in scratch_
    const Pose& end = scratch_[end_link_];
    const Eigen::AngleAxisd turn(target.orientation.normalized() * end.orientation.conjugate());
    const Vec3 rot = turn.axis() * turn.angle();
    e << target.position - end.position, w * rot;
    r.position_error = e.head<3>().norm();
    r.orientation_error = rot.norm();
    if (e.norm() < options_.tolerance || r.iterations >= options_.max_iterations) break;
    Eigen::Matrix<double, 6, Eigen::Dynamic> jw = j;
    jw.bottomRows<3>() *= w;
    const Eigen::Matrix<double, 6, 6> a = jw * jw.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    const auto solver = a.ldlt();
    Eigen::VectorXd dq = jw.transpose() * solver.solve(e);
    if (options_.rest.size() == n && r.iterations == 0) {
      // (I - J+ J) pulls towards the rest pose without moving the end effector (to first order).
      const Eigen::VectorXd pull = options_.rest_gain * (options_.rest - r.q);
      dq += pull - jw.transpose() * solver.solve(jw * pull);
    }
    r.q += dq;
    for (int k = 0; k < n; ++k) {
      const auto& limits = articulation_.links[joints_[k]].joint.limits;
      if (limits) r.q[k] = std::clamp(r.q[k], (*limits)[0], (*limits)[1]);
    }
    ++r.iterations;
  }
  return r;
}

}  // namespace goalbench::tasks::panda
