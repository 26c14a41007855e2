// Internal: the shapes a renderer draws, with the world pose of each.
#pragma once

#include "goalbench/physics/world.hpp"
#include "goalbench/render/camera.hpp"

#include <vector>

namespace goalbench::render::detail {

struct DrawnShape {
  const physics::Shape* shape;
  physics::Pose pose;  // the shape's own frame in the world: owner pose * shape.local
};

// Every visual shape of the scene (an owner with none: its collision shapes) at the world's poses.
void collect_drawn_shapes(const physics::World& world, std::vector<DrawnShape>& out);

// The world-frame box around a shape placed at `pose`; empty for an unbounded plane.
Bounds shape_bounds(const physics::Shape& shape, const physics::Pose& pose);

}  // namespace goalbench::render::detail
