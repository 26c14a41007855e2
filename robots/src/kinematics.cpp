// Forward kinematics from the description alone, for checks and for placing things before a
// world exists.
#include "goalbench/robots/urdf.hpp"

#include <stdexcept>

namespace goalbench::robots {

std::vector<physics::Pose> forward_kinematics(const physics::Articulation& articulation,
                                              const std::vector<double>& q) {
  const auto& links = articulation.links;
  if (q.size() != links.size()) {
    throw std::invalid_argument("forward_kinematics: articulation '" + articulation.name +
                                "' has " + std::to_string(links.size()) + " links, q has " +
                                std::to_string(q.size()) + " values");
  }
  std::vector<physics::Pose> poses(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const physics::Link& link = links[i];
    if (i == 0) {
      poses[i] = articulation.base_pose;
      continue;
    }
    if (link.parent < 0 || static_cast<std::size_t>(link.parent) >= i) {
      throw std::invalid_argument("forward_kinematics: link '" + link.name +
                                  "' does not come after its parent");
    }
    physics::Pose motion;
    switch (link.joint.type) {
      case physics::JointType::Revolute:
        motion.orientation = physics::Quat(Eigen::AngleAxisd(q[i], link.joint.axis));
        break;
      case physics::JointType::Prismatic:
        motion.position = q[i] * link.joint.axis;
        break;
      case physics::JointType::Fixed:
        break;
    }
    poses[i] = poses[link.parent] * link.joint.origin * motion;
  }
  return poses;
}

}  // namespace goalbench::robots
