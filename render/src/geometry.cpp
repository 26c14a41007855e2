#include "geometry.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace goalbench::render::detail {
namespace {

using physics::Vec3;

Vertex vertex(const Vec3& p, const Vec3& n) {
  return {{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
          {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())}};
}

// push_back, not insert of an initializer list: GCC 12 warns falsely (-Wstringop-overflow) on that.
void triangle(TriangleList& out, const Vertex& a, const Vertex& b, const Vertex& c) {
  out.push_back(a);
  out.push_back(b);
  out.push_back(c);
}

void quad(TriangleList& out, const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d) {
  triangle(out, a, b, c);
  triangle(out, a, c, d);
}

}  // namespace

TriangleList unit_box() {
  TriangleList out;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      Vec3 n = Vec3::Zero();
      n[axis] = sign;
      // Two in-face directions u, v with u x v = n.
      Vec3 u = Vec3::Zero(), v = Vec3::Zero();
      u[(axis + 1) % 3] = 1.0;
      v[(axis + 2) % 3] = 1.0;
      if (sign < 0) std::swap(u, v);
      quad(out, vertex(n - u - v, n), vertex(n + u - v, n), vertex(n + u + v, n), vertex(n - u + v, n));
    }
  return out;
}

TriangleList unit_sphere(int slices, int stacks) {
  TriangleList out;
  auto point = [&](int i, int j) {
    const double theta = std::numbers::pi * j / stacks;  // from +z down
    const double phi = 2 * std::numbers::pi * i / slices;
    return Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const Vec3 a = point(i, j), b = point(i, j + 1), c = point(i + 1, j + 1), d = point(i + 1, j);
      if (j > 0) triangle(out, vertex(a, a), vertex(b, b), vertex(d, d));
      if (j < stacks - 1) triangle(out, vertex(b, b), vertex(c, c), vertex(d, d));
    }
  return out;
}

TriangleList unit_cylinder(int slices) {
  TriangleList out;
  const Vec3 up = Vec3::UnitZ();
  for (int i = 0; i < slices; ++i) {
    const double p0 = 2 * std::numbers::pi * i / slices, p1 = 2 * std::numbers::pi * (i + 1) / slices;
    const Vec3 r0(std::cos(p0), std::sin(p0), 0), r1(std::cos(p1), std::sin(p1), 0);
    quad(out, vertex(r0 - up, r0), vertex(r1 - up, r1), vertex(r1 + up, r1), vertex(r0 + up, r0));
    triangle(out, vertex(up, up), vertex(r0 + up, up), vertex(r1 + up, up));
    triangle(out, vertex(-up, -up), vertex(r1 - up, -up), vertex(r0 - up, -up));
  }
  return out;
}

TriangleList capsule(double radius, double half_length, int slices, int stacks) {
  // A sphere split at its equator, the halves moved apart: rows 0..half are the upper hemisphere
  // (shifted up), rows half+1..2 half+1 the lower one (shifted down); the band between the two
  // equator rows is the cylinder.
  TriangleList out;
  const int half = std::max(stacks / 2, 2);
  const int last_band = 2 * half;
  auto point = [&](int i, int row) {
    const bool upper = row <= half;
    const double theta = std::numbers::pi * (upper ? row : row - 1) / (2 * half);
    const double phi = 2 * std::numbers::pi * i / slices;
    const Vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    return vertex(n * radius + Vec3(0, 0, upper ? half_length : -half_length), n);
  };
  for (int j = 0; j <= last_band; ++j)
    for (int i = 0; i < slices; ++i) {
      const Vertex a = point(i, j), b = point(i, j + 1), c = point(i + 1, j + 1), d = point(i + 1, j);
      if (j > 0) triangle(out, a, b, d);
      if (j < last_band) triangle(out, b, c, d);
    }
  return out;
}

TriangleList unit_plane() {
  TriangleList out;
  const Vec3 n = Vec3::UnitZ();
  quad(out, vertex(Vec3(-1, -1, 0), n), vertex(Vec3(1, -1, 0), n), vertex(Vec3(1, 1, 0), n),
       vertex(Vec3(-1, 1, 0), n));
  return out;
}

TriangleList mesh_triangles(const physics::Mesh& mesh, double crease_degrees) {
  // Weld vertices at the same position (STL files repeat them per triangle), then average the
  // normals of the faces around each corner that bend by less than the crease angle.
  std::map<std::tuple<double, double, double>, int> welded;
  std::vector<int> weld_of(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    weld_of[i] = welded.emplace(std::tuple{p.x(), p.y(), p.z()}, static_cast<int>(welded.size())).first->second;
  }
  const std::size_t n_faces = mesh.triangles.size();
  std::vector<Vec3> face_normal(n_faces);  // area-weighted
  std::vector<std::vector<int>> faces_at(welded.size());
  for (std::size_t f = 0; f < n_faces; ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    face_normal[f] = (b - a).cross(c - a);
    for (int k : t) faces_at[weld_of[k]].push_back(static_cast<int>(f));
  }
  const double cos_crease = std::cos(crease_degrees * std::numbers::pi / 180.0);
  TriangleList out;
  out.reserve(n_faces * 3);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const Vec3 own = face_normal[f].normalized();
    if (!own.allFinite()) continue;  // a degenerate triangle draws nothing
    for (int k : mesh.triangles[f]) {
      Vec3 sum = Vec3::Zero();
      for (int g : faces_at[weld_of[k]])
        if (face_normal[g].normalized().dot(own) >= cos_crease) sum += face_normal[g];
      const Vec3 n = sum.norm() > 0 ? sum.normalized() : own;
      out.push_back(vertex(mesh.vertices[k], n));
    }
  }
  return out;
}

}  // namespace goalbench::render::detail
