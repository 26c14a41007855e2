// Scripted policies for the Shadow-hand tasks, written against the observation and the hand's
// published kinematics only.
#pragma once

#include "goalbench/tasks/env.hpp"

#include <memory>
#include <string>

namespace goalbench::tasks::hand {

// HandReach-v0: inverse kinematics of the five tips onto the goal, sent as absolute servo targets.
// HandManipulate*: a finger gait that turns the object about the vertical axis towards the goal's
// heading, and holds still (zero action) once the heading is within the rotation threshold.
// Returns null if `id` is not a hand task.
std::unique_ptr<Policy> make_hand_expert(const std::string& id);

}  // namespace goalbench::tasks::hand
