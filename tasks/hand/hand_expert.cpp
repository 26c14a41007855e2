#include "hand_expert.hpp"

#include "goalbench/robots/urdf.hpp"
#include "hand.hpp"

#include <Eigen/Dense>

#include <array>
#include <cmath>

namespace goalbench::tasks::hand {
namespace {

using physics::Quat;
using physics::Vec3;

// Actuated joints (qpos index) in action order, and the four coupled distal joints.
constexpr std::array<int, HandEnv::kActuators> kActuatedJoint = {0,  1,  2,  3,  4,  6,  7,  8,  10, 11,
                                                                 12, 14, 15, 16, 17, 19, 20, 21, 22, 23};
constexpr std::array<int, 4> kMiddleJoint = {4, 8, 12, 17};  // FFJ1, MFJ1, RFJ1, LFJ1; J0 follows each
// Where a distal joint rests when its tendon drags it along: the low edge of the slack,
// 0.00705 J0 - 0.00805 J1 = -0.001.
double distal_of(double middle) { return std::clamp((0.00805 * middle - 0.001) / 0.00705, 0.0, 1.571); }

class ReachExpert final : public Policy {
 public:
  ReachExpert() : hand_(mounted_hand()) {
    static const std::array<const char*, HandEnv::kJoints> names = {
        "WRJ1", "WRJ0", "FFJ3", "FFJ2", "FFJ1", "FFJ0", "MFJ3", "MFJ2", "MFJ1", "MFJ0", "RFJ3", "RFJ2",
        "RFJ1", "RFJ0", "LFJ4", "LFJ3", "LFJ2", "LFJ1", "LFJ0", "THJ4", "THJ3", "THJ2", "THJ1", "THJ0"};
    for (int i = 0; i < HandEnv::kJoints; ++i) joint_link_[i] = hand_.joint_index(names[i]);
    int t = 0;
    for (const char* tip : {"fftip", "mftip", "rftip", "lftip", "thtip"}) tip_link_[t++] = hand_.require_link(tip);
    for (int a = 0; a < HandEnv::kActuators; ++a) range_[a] = *hand_.links[joint_link_[kActuatedJoint[a]]].joint.limits;
  }

  Vector act(const Observation& o) override {
    // Damped least squares from the present angles to servo targets that put the tips on the goal.
    Eigen::Matrix<double, HandEnv::kActuators, 1> x;
    for (int a = 0; a < HandEnv::kActuators; ++a) x[a] = o.observation[kActuatedJoint[a]];
    const Eigen::Matrix<double, 15, 1> goal = o.desired_goal;
    constexpr double kDelta = 1e-6, kDamping = 1e-4;
    for (int iteration = 0; iteration < 15; ++iteration) {
      const Eigen::Matrix<double, 15, 1> tips = tips_at(x);
      const Eigen::Matrix<double, 15, 1> error = goal - tips;
      if (error.norm() < 1e-4) break;
      Eigen::MatrixXd jacobian(15, HandEnv::kActuators);
      for (int a = 0; a < HandEnv::kActuators; ++a) {
        auto moved = x;
        moved[a] += kDelta;
        jacobian.col(a) = (tips_at(moved) - tips) / kDelta;
      }
      const Eigen::MatrixXd normal =
          jacobian.transpose() * jacobian + kDamping * Eigen::MatrixXd::Identity(HandEnv::kActuators, HandEnv::kActuators);
      x += normal.ldlt().solve(jacobian.transpose() * error);
      for (int a = 0; a < HandEnv::kActuators; ++a) x[a] = std::clamp(x[a], range_[a][0], range_[a][1]);
    }
    // The servos (kp 1 to 5) sag under the hand's weight: an integral term on each target
    // removes the static error between the angles asked for and the angles reached.
    Eigen::Matrix<double, HandEnv::kActuators, 1> reached;
    for (int a = 0; a < HandEnv::kActuators; ++a) reached[a] = o.observation[kActuatedJoint[a]];
    if (started_) offset_ += 0.5 * (last_solution_ - reached);
    started_ = true;
    last_solution_ = x;
    Vector action(HandEnv::kActuators);
    for (int a = 0; a < HandEnv::kActuators; ++a)
      action[a] = (x[a] + offset_[a] - 0.5 * (range_[a][0] + range_[a][1])) / (0.5 * (range_[a][1] - range_[a][0]));
    return action;
  }

  void reset(std::uint64_t) override {
    started_ = false;
    offset_.setZero();
  }

 private:
  Eigen::Matrix<double, 15, 1> tips_at(const Eigen::Matrix<double, HandEnv::kActuators, 1>& x) const {
    std::vector<double> q(hand_.links.size(), 0.0);
    for (int a = 0; a < HandEnv::kActuators; ++a) q[joint_link_[kActuatedJoint[a]]] = x[a];
    for (int middle : kMiddleJoint) q[joint_link_[middle + 1]] = distal_of(q[joint_link_[middle]]);
    const std::vector<physics::Pose> frames = robots::forward_kinematics(hand_, q);
    Eigen::Matrix<double, 15, 1> tips;
    for (int t = 0; t < HandEnv::kTips; ++t) tips.segment<3>(3 * t) = frames[tip_link_[t]].position;
    return tips;
  }

  const physics::Articulation& hand_;
  std::array<int, HandEnv::kJoints> joint_link_{};
  std::array<int, HandEnv::kTips> tip_link_{};
  std::array<std::array<double, 2>, HandEnv::kActuators> range_{};
  bool started_ = false;
  Eigen::Matrix<double, HandEnv::kActuators, 1> last_solution_, offset_ = Eigen::Matrix<double, HandEnv::kActuators, 1>::Zero();
};

// One periodic finger gait: action_i(t) = centre_i + amplitude_i sin(2 pi t / period + phase_i).
struct Gait {
  int period;
  std::array<std::array<double, 3>, HandEnv::kActuators> terms;  // centre, amplitude, phase
};

// Found by random search (150 gaits) then hill climbing (150 steps) over gaits of the wrist, the
// first finger and the thumb on HandManipulateBlockRotateZ-v0, scored by the block's turn about z
// over three seeded episodes with the block kept in the hand (docs/results.md, "Shadow hand"). On
// 20 other seeds the block turns by 100 degrees per episode on average in either direction.
constexpr Gait kClockwise = {8, {{{0.107004, 1, 5.03526}, {-0.526258, 1, 5.33399}, {0.403961, 0.332835, 4.3624}, {0.312491, 0.637721, -0.846162}, {0.832907, 0.883952, 6.05215}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {-0.686879, 0.62861, 2.11719}, {-0.813369, 0.630408, 3.01541}, {0.0472383, 0.0940259, 4.06007}, {0.376087, 0.200474, 4.23628}, {0.115066, 0.90694, -0.396289}}}};
constexpr Gait kCounter = {20, {{{0.112707, 0.984273, 5.41421}, {-0.240935, 0.418005, 5.85507}, {0.409381, 0, 2.00185}, {-0.141025, 0.662172, 3.83515}, {0.327159, 0.689303, 6.15705}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0.235079, 0.702128, 2.57011}, {0.32045, 0.372255, 1.82787}, {-0.145594, 0.606402, 4.0115}, {0.557828, 0.536749, 1.36195}, {-0.853601, 0.199623, 4.37216}}}};

// The heading error about the world's vertical axis from the object's orientation to the goal's.
double heading_error(const Eigen::Vector4d& object, const Eigen::Vector4d& goal) {
  const Quat r = Quat(goal[0], goal[1], goal[2], goal[3]) * Quat(object[0], object[1], object[2], object[3]).conjugate();
  return std::remainder(2.0 * std::atan2(r.z(), r.w()), 2.0 * M_PI);
}

class TurnExpert final : public Policy {
 public:
  void reset(std::uint64_t) override { t_ = 0; }
  Vector act(const Observation& o) override {
    const double error = heading_error(o.achieved_goal.tail<4>(), o.desired_goal.tail<4>());
    Vector action = Vector::Zero(HandEnv::kActuators);
    if (std::abs(error) < 0.05) return action;  // half the rotation threshold: hold
    const Gait& gait = error < 0 ? kClockwise : kCounter;
    for (int a = 0; a < HandEnv::kActuators; ++a) {
      const auto& [centre, amplitude, phase] = gait.terms[a];
      action[a] = centre + amplitude * std::sin(2.0 * M_PI * t_ / gait.period + phase);
    }
    ++t_;
    return action;
  }

 private:
  int t_ = 0;
};

}  // namespace

std::unique_ptr<Policy> make_hand_expert(const std::string& id) {
  if (id == "HandReach-v0") return std::make_unique<ReachExpert>();
  for (const ManipulateConfig& c : manipulate_configs())
    if (c.id == id) return std::make_unique<TurnExpert>();
  return nullptr;
}

}  // namespace goalbench::tasks::hand
