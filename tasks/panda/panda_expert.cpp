// Scripted experts for the Panda tasks, written against the observation layout only
// (tasks.md §4, docs/tasks.md): end effector (3), its velocity (3), [finger width (1)], then per
// object position (3), orientation (3 Euler or, Flip, 4 quaternion), velocity (3), angular velocity (3).
#include "panda.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace goalbench::tasks::panda {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kStep = 0.05;       // m of target motion per unit action
constexpr double kGain = 0.6;        // of the remaining distance per step: the arm carries on a little after
constexpr double kPushLimit = 0.5;   // largest action while pushing: fast motions make the arm sag and drag
constexpr double kCarryLimit = 0.7;  // largest action while carrying

Vector3d ee_of(const Observation& o) { return o.observation.head<3>(); }

// An action towards `target` from `from`, a fraction `gain` (times kGain) of the way, its largest
// axis at most `limit` (direction kept).
Vector toward(const Vector3d& from, const Vector3d& target, int dims, double fingers = 0.0, double gain = 1.0,
              double limit = 1.0) {
  gain *= kGain;
  Vector a = Vector::Zero(dims);
  Vector3d d = (target - from) / kStep * gain;
  const double largest = d.cwiseAbs().maxCoeff();
  if (largest > limit) d *= limit / largest;
  a.head<3>() = d;
  if (dims == 4) a[3] = fingers;
  return a;
}

class ReachExpert final : public Policy {
 public:
  Vector act(const Observation& o) override { return toward(ee_of(o), o.desired_goal, 3, 0.0, 1.0); }
};

// Pushes from behind along the object-goal line (gripper closed).
class PushExpert final : public Policy {
 public:
  void reset(std::uint64_t) override { phase_ = Phase::Approach; }

  Vector act(const Observation& o) override {
    const Vector3d ee = ee_of(o), object = o.observation.segment<3>(6);
    const Vector2d to_goal = o.desired_goal.head<2>() - object.head<2>();
    if (to_goal.norm() < kDone) phase_ = Phase::Done;
    if (phase_ == Phase::Done) {
      if (to_goal.norm() < kRetry) return toward(ee, Vector3d(ee.x(), ee.y(), 0.08), 3, 0.0, 1.0, kPushLimit);
      phase_ = Phase::Approach;
    }
    const Vector2d dir = to_goal.normalized();
    const Vector2d behind = object.head<2>() - dir * kBehind;
    const double off_line = (ee.head<2>() - behind).norm();
    switch (phase_) {
      case Phase::Approach: {
        if (off_line < 0.012) phase_ = Phase::Lower;
        // Travel above the cube's top (the fingertips reach 7 mm below the end effector; the arm
        // sags a little when it moves fast), then come down behind it.
        const double clearance = off_line > 0.025 ? 0.07 : 0.045;
        return toward(ee, Vector3d(behind.x(), behind.y(), object.z() + clearance), 3, 0.0, 1.0, kPushLimit);
      }
      case Phase::Lower:
        if (off_line > 0.03) phase_ = Phase::Approach;
        if (ee.z() - object.z() < 0.008) phase_ = Phase::Push;
        return toward(ee, Vector3d(behind.x(), behind.y(), object.z()), 3, 0.0, 1.0, kPushLimit);
      case Phase::Push: {
        if (off_line > 0.04) {  // lost the object: go round again
          phase_ = Phase::Approach;
          return toward(ee, Vector3d(ee.x(), ee.y(), object.z() + 0.07), 3, 0.0, 1.0, kPushLimit);
        }
        const Vector2d aim = o.desired_goal.head<2>() - dir * kBehind;
        // Slower near the goal: the cube slides on after the push stops.
        const double limit = std::min(kPushLimit, 0.15 + 6.0 * to_goal.norm());
        return toward(ee, Vector3d(aim.x(), aim.y(), object.z()), 3, 0.0, 0.8, limit);
      }
      case Phase::Done: break;
    }
    return Vector::Zero(3);
  }

 private:
  enum class Phase { Approach, Lower, Push, Done };
  static constexpr double kBehind = 0.06;  // cube half (0.02) + the closed pads (0.024) + a margin
  static constexpr double kDone = 0.015;
  static constexpr double kRetry = 0.035;
  Phase phase_ = Phase::Approach;
};

// Picks one cube and carries it to a goal: open, above, lower, close, lift and carry, release.
// The building block of PickAndPlace and Stack.
class Carrier {
 public:
  enum class Phase { Above, Lower, Close, Carry, Release, Done };
  static constexpr double kReleaseTolerance = 0.008;
  void start() { phase_ = Phase::Above, count_ = 0; }
  Phase phase() const { return phase_; }

  // `release`: open and rise once the cube is at the goal (Stack); PickAndPlace keeps holding.
  Vector act(const Vector3d& ee, const Vector3d& object, const Vector3d& goal, double width, bool release) {
    const Vector3d above(object.x(), object.y(), std::max(object.z() + 0.06, 0.08));
    switch (phase_) {
      case Phase::Above:
        if ((ee.head<2>() - object.head<2>()).norm() < 0.008 && width > 0.06) phase_ = Phase::Lower;
        return toward(ee, (ee.head<2>() - object.head<2>()).norm() < 0.02 ? above : Vector3d(above + Vector3d(0, 0, 0.02)),
                      4, 1.0);
      case Phase::Lower:
        if ((ee.head<2>() - object.head<2>()).norm() > 0.015) phase_ = Phase::Above;
        if (std::abs(ee.z() - object.z()) < 0.005) phase_ = Phase::Close, count_ = 0;
        return toward(ee, object, 4, 1.0, 1.0, kCarryLimit);
      case Phase::Close:
        if (++count_ >= 4) phase_ = Phase::Carry;
        return toward(ee, object, 4, -1.0, 1.0, kCarryLimit);
      case Phase::Carry: {
        if ((object - ee).norm() > 0.03) {  // dropped it
          phase_ = Phase::Above;
          return toward(ee, Vector3d(ee.x(), ee.y(), 0.1), 4, 1.0, 1.0, kCarryLimit);
        }
        const Vector3d offset = ee - object;
        Vector3d target = goal + offset;
        // Lift before travelling, so the cube does not drag over the table or the other cube.
        const double travel = (goal.head<2>() - object.head<2>()).norm();
        if (travel > 0.02) target.z() = std::max(target.z(), std::max(goal.z(), object.z()) + 0.05);
        if (release && (object - goal).norm() < kReleaseTolerance) phase_ = Phase::Release, count_ = 0;
        return toward(ee, target, 4, -1.0, 1.0, kCarryLimit);
      }
      case Phase::Release:
        if (++count_ >= 3) phase_ = Phase::Done;
        return toward(ee, ee, 4, 1.0, 1.0, kCarryLimit);
      case Phase::Done:
        return toward(ee, Vector3d(ee.x(), ee.y(), goal.z() + 0.1), 4, 1.0, 1.0, kCarryLimit);
    }
    return Vector::Zero(4);
  }

 private:
  Phase phase_ = Phase::Above;
  int count_ = 0;
};

class PickAndPlaceExpert final : public Policy {
 public:
  void reset(std::uint64_t) override { carrier_.start(); }
  Vector act(const Observation& o) override {
    return carrier_.act(ee_of(o), o.observation.segment<3>(7), o.desired_goal, o.observation[6], false);
  }

 private:
  Carrier carrier_;
};

// Cube 1 to the first goal, then cube 2 onto it. A cube 2 that starts on or next to cube 1, or
// where cube 1 must go, is first put aside.
class StackExpert final : public Policy {
 public:
  void reset(std::uint64_t) override {
    stage_ = Stage::Decide;
    carrier_.start();
  }

  Vector act(const Observation& o) override {
    const Vector3d ee = ee_of(o), cube1 = o.observation.segment<3>(7), cube2 = o.observation.segment<3>(19);
    const double width = o.observation[6];
    const Vector3d g1 = o.desired_goal.head<3>(), g2 = o.desired_goal.tail<3>();
    if (stage_ == Stage::Decide) {
      // (The second cube is still falling at the first step: its height says nothing yet.)
      const bool in_the_way = (cube2.head<2>() - cube1.head<2>()).norm() < 0.07 ||
                              (cube2.head<2>() - g1.head<2>()).norm() < 0.07;
      stage_ = in_the_way ? Stage::Aside : Stage::First;
      if (in_the_way) aside_ = park(cube1, g1);
      carrier_.start();
    }
    Vector a = Vector::Zero(4);
    switch (stage_) {
      case Stage::Aside:
        a = carrier_.act(ee, cube2, aside_, width, true);
        if (carrier_.phase() == Carrier::Phase::Done) next(Stage::First);
        break;
      case Stage::First:
        a = carrier_.act(ee, cube1, g1, width, true);
        if (carrier_.phase() == Carrier::Phase::Done) next(Stage::Second);
        break;
      case Stage::Second:
        a = carrier_.act(ee, cube2, g2 + Vector3d(0, 0, 0.002), width, true);
        if (carrier_.phase() == Carrier::Phase::Done) next(Stage::Hold);
        break;
      case Stage::Hold:
        a = toward(ee, Vector3d(ee.x(), ee.y(), g2.z() + 0.08), 4, 1.0);
        break;
      case Stage::Decide: break;
    }
    return a;
  }

 private:
  enum class Stage { Decide, Aside, First, Second, Hold };
  void next(Stage s) {
    stage_ = s;
    carrier_.start();
  }
  // A spot on the table well away from cube 1 and its goal.
  static Vector3d park(const Vector3d& cube1, const Vector3d& g1) {
    Vector3d best(0, 0, 0.02);
    double best_clearance = -1;
    for (double x = -0.15; x <= 0.151; x += 0.05)
      for (double y = -0.15; y <= 0.151; y += 0.05) {
        const Vector2d p(x, y);
        const double clearance = std::min((p - cube1.head<2>()).norm(), (p - g1.head<2>()).norm());
        if (clearance > best_clearance) best_clearance = clearance, best = Vector3d(x, y, 0.02);
      }
    return best;
  }
  Stage stage_ = Stage::Decide;
  Carrier carrier_;
  Vector3d aside_ = Vector3d::Zero();
};

// Strikes the puck once from behind after a run-up, at the speed that friction brings to rest on
// the goal (v^2 = 2 a d), and pulls back as soon as the puck has it.
class SlideExpert final : public Policy {
 public:
  void reset(std::uint64_t) override { phase_ = Phase::Approach, strike_steps_ = 0; }

  Vector act(const Observation& o) override {
    const Vector3d ee = ee_of(o), puck = o.observation.segment<3>(6);
    const Vector2d puck_velocity = o.observation.segment<2>(12);
    if (phase_ == Phase::Approach || phase_ == Phase::Lower) {
      const Vector2d to_goal = o.desired_goal.head<2>() - puck.head<2>();
      dir_ = to_goal.normalized();
      speed_ = std::sqrt(2 * kDeceleration * to_goal.norm());  // m/s the puck needs
    }
    const Vector2d behind = puck.head<2>() - dir_ * kRunUp;
    const double off_line = (ee.head<2>() - behind).norm();
    switch (phase_) {
      case Phase::Approach:
        if (off_line < 0.008) phase_ = Phase::Lower;
        return toward(ee, Vector3d(behind.x(), behind.y(), puck.z() + 0.06), 3, 0.0, 1.0, 0.6);
      case Phase::Lower:
        if (off_line > 0.02) phase_ = Phase::Approach;
        if (ee.z() - puck.z() < kStrikeHeight + 0.004) phase_ = Phase::Strike;
        return toward(ee, Vector3d(behind.x(), behind.y(), puck.z() + kStrikeHeight), 3, 0.0, 1.0, 0.6);
      case Phase::Strike: {
        // Push along the current puck-goal line, steering the contact back behind the puck, until
        // the puck runs at the speed that stops it on the goal.
        const Vector2d to_goal = o.desired_goal.head<2>() - puck.head<2>();
        const Vector2d line = to_goal.normalized();
        const double needed = std::sqrt(2 * kDeceleration * to_goal.norm());
        if (++strike_steps_ > 20 || puck_velocity.dot(line) > kEnough * needed) {
          phase_ = Phase::Retreat;
          Vector back = toward(ee, Vector3d(ee.x(), ee.y(), puck.z() + 0.1), 3);
          back.head<2>() = -line * 0.5;
          return back;
        }
        const Vector2d contact = puck.head<2>() - line * kContact;
        Vector a = toward(ee, Vector3d(ee.x(), ee.y(), puck.z() + kStrikeHeight), 3);
        const Vector2d v = line * std::min(1.0, needed / kFullSpeed * kKick) + (contact - ee.head<2>()) / kStep * kSteer;
        a.head<2>() = v / std::max(1.0, v.cwiseAbs().maxCoeff());
        return a;
      }
      case Phase::Retreat:
        return toward(ee, Vector3d(ee.x(), ee.y(), puck.z() + 0.1), 3);
    }
    return Vector::Zero(3);
  }

 private:
  enum class Phase { Approach, Lower, Strike, Retreat };
  static constexpr double kStrikeHeight = 0.01;  // the pads' lower half meets the puck's upper half
  static constexpr double kRunUp = 0.08;         // m behind the puck's centre to start from
  static constexpr double kContact = 0.04;       // puck radius 0.03 + the pads' half thickness 0.01
  static constexpr double kSteer = 0.3;          // of the contact point's offset corrected per step
  static constexpr double kFullSpeed = 1.25;     // m/s of the target at a unit action (0.05 m / 0.04 s)
  static constexpr double kDeceleration = 0.27;  // m/s^2 of the puck, measured (friction 0.02 and rolling)
  static constexpr double kKick = 1.45;  // commanded over wanted speed: the arm lags its target
  static constexpr double kEnough = 1.0;  // let go once the puck has the speed needed
  Phase phase_ = Phase::Approach;
  Vector2d dir_ = Vector2d::UnitX();
  double speed_ = 0;
  int strike_steps_ = 0;
};

// Best effort: plans up to three quarter turns about world +-x/+-y towards the goal orientation and
// makes the first, rolling the cube like a die under a palm (the closed pads press on the leading
// half of its top face and drag it), then plans again; stays when no sequence brings it nearer.
// Most drags slide the cube or slip over it instead (the press is weak through the servos); see
// docs/results.md.
class FlipExpert final : public Policy {
 public:
  void reset(std::uint64_t) override { phase_ = Phase::Choose; }

  Vector act(const Observation& o) override {
    const Vector3d ee = ee_of(o), cube = o.observation.segment<3>(7);
    const Eigen::Quaterniond q(o.observation[13], o.observation[10], o.observation[11], o.observation[12]);
    const Eigen::Quaterniond g(o.desired_goal[3], o.desired_goal[0], o.desired_goal[1], o.desired_goal[2]);
    auto distance = [&](const Eigen::Quaterniond& a) {
      const double d = a.normalized().coeffs().dot(g.normalized().coeffs());
      return 1 - d * d;
    };
    if (phase_ == Phase::Choose) {
      // The sequence of up to three quarter turns (about world +-x or +-y) that leaves the cube
      // nearest the goal; its first turn is the one to make (none if staying is as near).
      const std::array<Vector3d, 4> axes = {Vector3d::UnitX(), -Vector3d::UnitX(), Vector3d::UnitY(), -Vector3d::UnitY()};
      const auto turn = [&](int k) { return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, axes[k])); };
      // Each turn costs 0.02 of distance, so shorter sequences win ties.
      best_ = -1;
      double best_cost = distance(q);
      for (int k1 = 0; k1 < 4; ++k1) {
        const Eigen::Quaterniond q1 = turn(k1) * q;
        if (distance(q1) + 0.02 < best_cost) best_cost = distance(q1) + 0.02, best_ = k1;
        for (int k2 = 0; k2 < 4; ++k2) {
          const Eigen::Quaterniond q2 = turn(k2) * q1;
          if (distance(q2) + 0.04 < best_cost) best_cost = distance(q2) + 0.04, best_ = k1;
          for (int k3 = 0; k3 < 4; ++k3) {
            const double d3 = distance(turn(k3) * q2) + 0.06;
            if (d3 < best_cost) best_cost = d3, best_ = k1;
          }
        }
      }
      if (best_ < 0) return toward(ee, Vector3d(ee.x(), ee.y(), 0.12), 4, -1.0);
      // A positive quarter turn about n moves the top of the cube along n x z: push it there.
      push_ = axes[best_].cross(Vector3d::UnitZ());
      start_ = cube;
      phase_ = Phase::Approach;
    }
    const Vector2d dir = push_.head<2>();
    switch (phase_) {
      case Phase::Approach:
        // Above the leading half of the top face: pressed there, the cube's weight and the press
        // resist rolling least and sliding most (rolling about the far bottom edge needs a drag
        // of half the weight; sliding needs half of weight and press together).
        if ((ee.head<2>() - start_.head<2>() - dir * kLead).norm() < 0.006) phase_ = Phase::Lower;
        return toward(ee, Vector3d(start_.x() + dir.x() * kLead, start_.y() + dir.y() * kLead, 0.09), 4, -1.0);
      case Phase::Lower:
        if (ee.z() < kPress + 0.006) phase_ = Phase::Push, steps_ = 0;  // resting on the top
        return toward(ee, Vector3d(ee.x(), ee.y(), kPress), 4, -1.0, 1.0, 0.5);
      case Phase::Push: {
        // Rolls it like a die under a palm: the closed pads press on the top face and drag it
        // along (their friction 1.0 against the table's 0.5 below).
        ++steps_;
        const Vector2d through = start_.head<2>() + dir * 0.07;
        if (steps_ > 14) phase_ = Phase::Rise;
        return toward(ee, Vector3d(through.x(), through.y(), kPressTarget), 4, -1.0, 1.0, kRollLimit);
      }
      case Phase::Rise:
        if (ee.z() > 0.085) phase_ = Phase::Choose;
        return toward(ee, Vector3d(ee.x(), ee.y(), 0.1), 4, -1.0);
      case Phase::Choose: break;
    }
    return Vector::Zero(4);
  }

 private:
  enum class Phase { Choose, Approach, Lower, Push, Rise };
  static constexpr double kPress = 0.043;  // end effector height pressing the top (fingertips 7 mm lower)
  static constexpr double kLead = 0.01;       // pad centre ahead of the cube's centre
  static constexpr double kRollLimit = 0.3;    // slow: a fast drag slides the cube instead
  static constexpr double kPressTarget = 0.02;  // aimed 2.7 cm into the cube: the servos press down
  Phase phase_ = Phase::Choose;
  int best_ = -1, steps_ = 0;
  Vector3d push_ = Vector3d::UnitX(), start_ = Vector3d::Zero();
};

}  // namespace

std::unique_ptr<Policy> make_panda_expert(const std::string& id) {
  if (id == "PandaReach-v3") return std::make_unique<ReachExpert>();
  if (id == "PandaPush-v3") return std::make_unique<PushExpert>();
  if (id == "PandaSlide-v3") return std::make_unique<SlideExpert>();
  if (id == "PandaPickAndPlace-v3") return std::make_unique<PickAndPlaceExpert>();
  if (id == "PandaStack-v3") return std::make_unique<StackExpert>();
  if (id == "PandaFlip-v3") return std::make_unique<FlipExpert>();
  return nullptr;
}

}  // namespace goalbench::tasks::panda
