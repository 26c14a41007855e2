#include "fetch_expert.hpp"

#include "goalbench/tasks/fetch_params.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace goalbench::tasks::fetch {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Observation layout (tasks.md §3.4): grip position, then (object tasks) object position.
Vector3d grip_of(const Observation& o) { return o.observation.head<3>(); }
Vector3d object_of(const Observation& o) { return o.observation.segment<3>(3); }

// An action that moves the gripper towards `target`, at most one full step per axis.
Vector toward(const Vector3d& grip, const Vector3d& target, double gripper, double gain = 1.5) {
  Vector a(4);
  a.head<3>() = ((target - grip) / kActionScale * gain).cwiseMax(-1.0).cwiseMin(1.0);
  a[3] = gripper;
  return a;
}

class ReachExpert final : public Policy {
 public:
  Vector act(const Observation& o) override { return toward(grip_of(o), o.desired_goal, 0.0); }
};

// Pushes from behind: line up behind the object on the object-goal line, lower, push along it.
class PushExpert final : public Policy {
 public:
  void reset(std::uint64_t) override { phase_ = Phase::Approach; }

  Vector act(const Observation& o) override {
    const Vector3d grip = grip_of(o), object = object_of(o);
    const Vector2d to_goal = o.desired_goal.head<2>() - object.head<2>();
    // Well inside the threshold: let go and keep clear, unless the object drifts back out.
    if (to_goal.norm() < kDone) phase_ = Phase::Done;
    if (phase_ == Phase::Done) {
      if (to_goal.norm() < kRetry) return toward(grip, Vector3d(grip.x(), grip.y(), object.z() + 0.06), 0.0);
      phase_ = Phase::Approach;
    }
    const Vector2d dir = to_goal.normalized();
    const Vector2d behind = object.head<2>() - dir * kBehind;
    const double off_line = (grip.head<2>() - behind).norm();
    switch (phase_) {
      case Phase::Approach:
        if (off_line < 0.01) phase_ = Phase::Lower;
        return toward(grip, Vector3d(behind.x(), behind.y(), object.z() + 0.06), 0.0);
      case Phase::Lower:
        if (off_line > 0.03) phase_ = Phase::Approach;
        if (grip.z() - object.z() < 0.01) phase_ = Phase::Push;
        return toward(grip, Vector3d(behind.x(), behind.y(), object.z()), 0.0);
      case Phase::Done:
        break;
      case Phase::Push: {
        if (off_line > 0.035) {  // lost the object: go round again
          phase_ = Phase::Approach;
          return toward(grip, Vector3d(grip.x(), grip.y(), object.z() + 0.06), 0.0);
        }
        // Aim at the spot behind the goal, so the object stops on it; correct sideways drift.
        const Vector2d aim = o.desired_goal.head<2>() - dir * kBehind;
        // Slower than the approach: on the pyramid's diagonals a pushed block slides on further.
        return toward(grip, Vector3d(aim.x(), aim.y(), object.z()), 0.0, 0.8);
      }
    }
    return toward(grip, grip, 0.0);
  }

 private:
  enum class Phase { Approach, Lower, Push, Done };
  static constexpr double kBehind = 0.05;
  static constexpr double kDone = 0.015;   // of the 0.05 threshold
  static constexpr double kRetry = 0.035;
  Phase phase_ = Phase::Approach;
};

// Opens, goes above the object, lowers, closes, carries to the goal.
class PickAndPlaceExpert final : public Policy {
 public:
  void reset(std::uint64_t) override {
    phase_ = Phase::Above;
    closing_ = 0;
  }

  Vector act(const Observation& o) override {
    const Vector3d grip = grip_of(o), object = object_of(o);
    const Vector3d above(object.x(), object.y(), object.z() + 0.08);
    switch (phase_) {
      case Phase::Above:
        if ((grip.head<2>() - object.head<2>()).norm() < 0.008) phase_ = Phase::Lower;
        return toward(grip, above, 1.0);
      case Phase::Lower:
        if ((grip.head<2>() - object.head<2>()).norm() > 0.02) phase_ = Phase::Above;
        if (std::abs(grip.z() - object.z()) < 0.006) phase_ = Phase::Close;
        return toward(grip, object, 1.0);
      case Phase::Close:
        if (++closing_ >= 4) phase_ = Phase::Carry;
        return toward(grip, object, -1.0);
      case Phase::Carry:
        if ((object - grip).norm() > 0.04) {  // dropped it
          phase_ = Phase::Above;
          closing_ = 0;
        }
        return toward(grip, Vector3d(o.desired_goal) + (grip - object), -1.0);
    }
    return toward(grip, grip, 0.0);
  }

 private:
  enum class Phase { Above, Lower, Close, Carry };
  Phase phase_ = Phase::Above;
  int closing_ = 0;
};

// Lines up behind the puck and strikes it, with the launch velocity that friction brings to
// rest on the goal (pyramid_launch_velocity). The arm reaches only ~0.2 m past the puck's start, so
// pushing it all the way is not an option; a strike at full speed sends the puck ~0.5 m, nearer
// goals are reachable. The fingers' flat front faces world +x (the gripper's yaw is not controlled),
// so a strike at an angle sends the puck off nearer to +x than it was aimed: the aim comes from a
// table of strike angle against the puck's launch heading, measured on this model (degrees from +x).
double strike_angle(double heading_degrees) {
  static constexpr std::array<std::array<double, 2>, 21> kHeadingToStrike = {{
      {-68.1, -60}, {-60.3, -55}, {-51.3, -50}, {-43.8, -45}, {-34.5, -40}, {-27.7, -35}, {-18.8, -30},
      {-11.3, -25}, {-6.3, -20},  {-2.0, -10},  {1.5, 5},     {5.7, 15},    {7.5, 20},    {14.7, 25},
      {20.3, 30},   {25.5, 35},   {35.6, 40},   {44.1, 45},   {49.0, 50},   {58.3, 55},   {64.6, 60}}};
  if (heading_degrees <= kHeadingToStrike.front()[0]) return kHeadingToStrike.front()[1];
  for (std::size_t i = 1; i < kHeadingToStrike.size(); ++i) {
    const auto& [h1, s1] = kHeadingToStrike[i];
    if (heading_degrees <= h1) {
      const auto& [h0, s0] = kHeadingToStrike[i - 1];
      return s0 + (s1 - s0) * (heading_degrees - h0) / (h1 - h0);
    }
  }
  return kHeadingToStrike.back()[1];
}

// The velocity that leaves a puck at rest `offset` away on a table with MuJoCo's pyramidal friction
// cone (the reference's, reproduced on every backend), its contact frame's axes world x and y:
// friction decelerates only the larger velocity component, by `deceleration`, until the two are
// equal, then both by half of it. From v = (u, w), u >= w >= 0, the puck travels
// ((u^2 + w^2) / 2a, u w / a); inverted here.
Vector2d pyramid_launch_velocity(const Vector2d& offset, double deceleration) {
  const bool swapped = std::abs(offset.y()) > std::abs(offset.x());
  const double major = std::abs(swapped ? offset.y() : offset.x()), minor = std::abs(swapped ? offset.x() : offset.y());
  if (major == 0) return Vector2d::Zero();
  const double q = minor / major;                                   // = 2 r / (1 + r^2), r = w / u
  const double r = q > 0 ? (1 - std::sqrt(1 - q * q)) / q : 0.0;
  const double u = std::sqrt(2 * deceleration * major / (1 + r * r)), w = r * u;
  const double along_x = swapped ? w : u, along_y = swapped ? u : w;
  return {std::copysign(along_x, offset.x()), std::copysign(along_y, offset.y())};
}

class SlideExpert final : public Policy {
 public:
  void reset(std::uint64_t) override {
    phase_ = Phase::Approach;
    strike_steps_ = 0;
  }

  Vector act(const Observation& o) override {
    const Vector3d grip = grip_of(o), object = object_of(o);
    if (phase_ == Phase::Approach || phase_ == Phase::Lower) {
      const Vector2d launch = pyramid_launch_velocity(o.desired_goal.head<2>() - object.head<2>(), kDeceleration);
      const double heading = std::atan2(launch.y(), launch.x()) * 180 / M_PI;
      const double aim = strike_angle(heading) * M_PI / 180;
      dir_ = Vector2d(std::cos(aim), std::sin(aim));
      // The puck leaves at about kKick times the commanded speed (measured on this model).
      action_ = std::clamp(launch.norm() / kKick, 0.05, 1.0);
    }
    const Vector2d behind = object.head<2>() - dir_ * kBehind;
    const double off_line = (grip.head<2>() - behind).norm();
    switch (phase_) {
      case Phase::Approach:
        if (off_line < 0.006) phase_ = Phase::Lower;
        // The gripper starts near the puck: rise clear of it first, or the sweep knocks it away.
        if (grip.z() < object.z() + 0.04 && (grip.head<2>() - object.head<2>()).norm() < 0.1)
          return toward(grip, Vector3d(grip.x(), grip.y(), object.z() + 0.05), 0.0);
        return toward(grip, Vector3d(behind.x(), behind.y(), object.z() + 0.05), 0.0);
      case Phase::Lower:
        if (off_line > 0.02) phase_ = Phase::Approach;
        if (grip.z() - object.z() < 0.006) phase_ = Phase::Strike;
        return toward(grip, Vector3d(behind.x(), behind.y(), object.z()), 0.0);
      case Phase::Strike:
      case Phase::Push: {
        // The kick depends on the contact model (MuJoCo's softer contacts send the puck off at ~80%
        // of Bullet's speed), so after it the puck's speed is measured against what the goal needs
        // from where the puck now is, and while it is short the gripper's target moves on at that
        // speed. The gripper lags its target (~0.6 of its speed), so it touches the puck again only
        // when the kick left it well short: a top-up, not a second strike.
        const Vector2d object_velocity = (o.observation.segment<2>(14) + o.observation.segment<2>(20)) / kControlDt;
        const double needed = pyramid_launch_velocity(o.desired_goal.head<2>() - object.head<2>(), kDeceleration).norm();
        if (phase_ == Phase::Strike && object_velocity.norm() > 0.05) phase_ = Phase::Push;
        if (++strike_steps_ > kStrikeSteps || (phase_ == Phase::Push && object_velocity.norm() >= needed)) {
          phase_ = Phase::Retreat;
          Vector back = toward(grip, Vector3d(grip.x(), grip.y(), object.z() + 0.1), 0.0);
          back.head<2>() = -dir_ * action_;
          return back;
        }
        if (phase_ == Phase::Push) action_ = std::clamp(kPushMargin * needed / kTargetSpeed, 0.05, 1.0);
        Vector a = toward(grip, Vector3d(grip.x(), grip.y(), object.z()), 0.0);
        a.head<2>() = dir_ * action_;
        return a;
      }
      case Phase::Retreat:
        return toward(grip, Vector3d(grip.x(), grip.y(), object.z() + 0.1), 0.0);
    }
    return toward(grip, grip, 0.0);
  }

 private:
  enum class Phase { Approach, Lower, Strike, Push, Retreat };
  static constexpr double kBehind = 0.05;
  static constexpr double kDeceleration = 1.0;  // m/s^2 along an axis: friction 0.1 on the puck, as measured
  static constexpr double kKick = 0.9;          // puck speed (m/s) per unit of strike action, on Bullet
  static constexpr int kStrikeSteps = 12;
  static constexpr double kTargetSpeed = kActionScale / kControlDt;  // m/s of the gripper's target per unit action
  static constexpr double kPushMargin = 1.05;  // the top-up aims a little above the needed speed
  Phase phase_ = Phase::Approach;
  Vector2d dir_ = Vector2d::UnitX();
  double action_ = 0;
  int strike_steps_ = 0;
};

}  // namespace

std::unique_ptr<Policy> make_fetch_expert(const std::string& id) {
  if (id == "FetchReach-v1") return std::make_unique<ReachExpert>();
  if (id == "FetchPush-v1") return std::make_unique<PushExpert>();
  if (id == "FetchSlide-v1") return std::make_unique<SlideExpert>();
  if (id == "FetchPickAndPlace-v1") return std::make_unique<PickAndPlaceExpert>();
  return nullptr;
}

}  // namespace goalbench::tasks::fetch
