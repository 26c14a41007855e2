#pragma once

#include "goalbench/physics/world.hpp"

#include <memory>

namespace goalbench::physics {

// Bullet's Featherstone multibody (btMultiBody) in double precision.
std::unique_ptr<World> make_bullet_world(const Scene& scene);

}  // namespace goalbench::physics
