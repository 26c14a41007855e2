// Rotation conventions of the reference tasks (gym's robotics/rotations.py), shared by the Fetch
// and Shadow-hand tasks and their MuJoCo references. Quaternions are (w, x, y, z); Euler angles rotate about x, then the new
// y, then the new z (R = Rx Ry Rz), MuJoCo's default.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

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

inline Eigen::Matrix3d euler2mat(const Eigen::Vector3d& e) {
  const double ai = -e[2], aj = -e[1], ak = -e[0];
  const double si = std::sin(ai), sj = std::sin(aj), sk = std::sin(ak);
  const double ci = std::cos(ai), cj = std::cos(aj), ck = std::cos(ak);
  const double cc = ci * ck, cs = ci * sk, sc = si * ck, ss = si * sk;
  Eigen::Matrix3d m;
  m << cj * ci, cj * si, -sj,
       sj * cs - sc, sj * ss + cc, cj * sk,
       sj * cc + ss, sj * sc - cs, cj * ck;
  return m;
}

inline Eigen::Vector4d euler2quat(const Eigen::Vector3d& e) {
  const double ai = e[2] / 2, aj = -e[1] / 2, ak = e[0] / 2;
  const double si = std::sin(ai), sj = std::sin(aj), sk = std::sin(ak);
  const double ci = std::cos(ai), cj = std::cos(aj), ck = std::cos(ak);
  const double cc = ci * ck, cs = ci * sk, sc = si * ck, ss = si * sk;
  return {cj * cc + sj * ss, cj * cs - sj * sc, -(cj * ss + sj * cc), cj * sc - sj * cs};
}

// Like the reference, accepts an unnormalised quaternion and maps a (near) zero one to identity.
inline Eigen::Matrix3d quat2mat(const Eigen::Vector4d& q) {
  const double nq = q.squaredNorm();
  if (!(nq > std::numeric_limits<double>::epsilon())) return Eigen::Matrix3d::Identity();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double s = 2.0 / nq;
  const double X = x * s, Y = y * s, Z = z * s;
  const double wX = w * X, wY = w * Y, wZ = w * Z;
  const double xX = x * X, xY = x * Y, xZ = x * Z;
  const double yY = y * Y, yZ = y * Z, zZ = z * Z;
  Eigen::Matrix3d m;
  m << 1.0 - (yY + zZ), xY - wZ, xZ + wY,
       xY + wZ, 1.0 - (xX + zZ), yZ - wX,
       xZ - wY, yZ + wX, 1.0 - (xX + yY);
  return m;
}

inline Eigen::Vector3d quat2euler(const Eigen::Vector4d& q) { return mat2euler(quat2mat(q)); }

inline Eigen::Vector4d quat_conjugate(const Eigen::Vector4d& q) { return {q[0], -q[1], -q[2], -q[3]}; }

// Hamilton product a ⊗ b: rotating by b first, then by a (in the world frame).
inline Eigen::Vector4d quat_mul(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] + a[2] * b[0] + a[3] * b[1] - a[1] * b[3],
          a[0] * b[3] + a[3] * b[0] + a[1] * b[2] - a[2] * b[1]};
}

// manipulate.py's quat_from_angle_and_axis: the axis is normalised first, any non-zero one will do.
inline Eigen::Vector4d quat_from_angle_and_axis(double angle, const Eigen::Vector3d& axis) {
  Eigen::Vector4d q;
  q << std::cos(angle / 2), std::sin(angle / 2) * (axis / axis.norm());
  return q / q.norm();
}

// get_parallel_rotations(): the 24 rotations that map the coordinate axes onto the coordinate
// axes, as Euler triples in the reference's order (every triple of multiples of 90 degrees in
// itertools.product order, canonicalised through the matrix, first occurrences kept), which its
// samplers index into.
inline const std::array<Eigen::Vector3d, 24>& get_parallel_rotations() {
  static const std::array<Eigen::Vector3d, 24> rotations = [] {
    const double quarter = std::numbers::pi / 2;
    const std::array<double, 4> mult90 = {0.0, quarter, -quarter, std::numbers::pi};
    std::vector<Eigen::Vector3d> found;
    for (double a : mult90)
      for (double b : mult90)
        for (double c : mult90) {
          // nearbyint rounds half to even, like np.round.
          Eigen::Vector3d canonical = (mat2euler(euler2mat(Eigen::Vector3d(a, b, c))) / quarter)
                                          .unaryExpr([](double v) { return std::nearbyint(v); });
          if (canonical[0] == -2) canonical[0] = 2;
          if (canonical[2] == -2) canonical[2] = 2;
          canonical *= quarter;
          if (std::find(found.begin(), found.end(), canonical) == found.end()) found.push_back(canonical);
        }
    if (found.size() != 24) throw std::logic_error("get_parallel_rotations: expected 24 rotations");
    std::array<Eigen::Vector3d, 24> out;
    std::copy(found.begin(), found.end(), out.begin());
    return out;
  }();
  return rotations;
}

}  // namespace goalbench::tasks
