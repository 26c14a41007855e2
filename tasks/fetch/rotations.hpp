// Rotation conventions of the reference tasks (gym's robotics/rotations.py).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace goalbench::tasks {

// Euler angles of a rotation matrix, rotating x then y then z (R = Rx Ry Rz), exactly as the
// reference's mat2euler, including its branch near gimbal lock.
inline Eigen::Vector3d mat2euler(const Eigen::Matrix3d& m) {
  const double eps4 = std::numeric_limits<double>::epsilon() * 4.0;
  const double cy = std::sqrt(m(2, 2) * m(2, 2) + m(1, 2) * m(1, 2));
  Eigen::Vector3d e;
  if (cy > eps4) {
    e[2] = -std::atan2(m(0, 1), m(0, 0));
    e[1] = -std::atan2(-m(0, 2), cy);
    e[0] = -std::atan2(m(1, 2), m(2, 2));
  } else {
    e[2] = -std::atan2(-m(1, 0), m(1, 1));
    e[1] = -std::atan2(-m(0, 2), cy);
    e[0] = 0.0;
  }
  return e;
}

}  // namespace goalbench::tasks
