#pragma once

#include "goalbench/physics/world.hpp"

#include <memory>

namespace goalbench::physics {

// MuJoCo 2.2: the scene compiled to MJCF (mjcf.hpp), loaded from memory, stepped with mj_step.
std::unique_ptr<World> make_mujoco_world(const Scene& scene);

}  // namespace goalbench::physics
