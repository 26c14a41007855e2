// Internal: triangle meshes of the primitives (unit sized, scaled by the model matrix where the
// shape allows it) and of scene meshes, with normals, ready for a vertex buffer.
#pragma once

#include "goalbench/physics/scene.hpp"

#include <vector>

namespace goalbench::render::detail {

struct Vertex {
  float position[3];
  float normal[3];
};

// Three vertices per triangle, counter-clockwise seen from outside.
using TriangleList = std::vector<Vertex>;

TriangleList unit_box();                      // [-1, 1]^3
TriangleList unit_sphere(int slices, int stacks);  // radius 1 (also ellipsoids, scaled per axis)
TriangleList unit_cylinder(int slices);       // radius 1, z in [-1, 1], capped
TriangleList capsule(double radius, double half_length, int slices, int stacks);  // not scalable
TriangleList unit_plane();                    // [-1, 1]^2 at z = 0, normal +z
// Smooth normals within creases of less than crease_degrees, flat across sharper edges.
TriangleList mesh_triangles(const physics::Mesh& mesh, double crease_degrees = 35.0);

}  // namespace goalbench::render::detail
