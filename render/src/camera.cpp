#include "goalbench/render/camera.hpp"

#include "drawn_shapes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace goalbench::render {

using physics::Camera;
using physics::Vec3;

namespace {
double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }
}  // namespace

Camera CameraOverrides::apply(Camera camera) const {
  if (lookat) camera.lookat = *lookat;
  if (distance) camera.distance = *distance;
  if (azimuth) camera.azimuth = *azimuth;
  if (elevation) camera.elevation = *elevation;
  if (fovy) camera.fovy = *fovy;
  return camera;
}

namespace detail {

void collect_drawn_shapes(const physics::World& world, std::vector<DrawnShape>& out) {
  out.clear();
  const physics::Scene& scene = world.scene();
  auto add = [&](const std::vector<physics::Shape>& visual, const std::vector<physics::Shape>& collision,
                 const physics::Pose& owner) {
    for (const physics::Shape& shape : visual.empty() ? collision : visual) out.push_back({&shape, owner * shape.local});
  };
  for (std::size_t a = 0; a < scene.articulations.size(); ++a) {
    const physics::Articulation& articulation = scene.articulations[a];
    for (std::size_t l = 0; l < articulation.links.size(); ++l) {
      const physics::Link& link = articulation.links[l];
      if (link.visual.empty() && link.collision.empty()) continue;
      add(link.visual, link.collision,
          world.frame_pose(physics::FrameRef::of_link(static_cast<int>(a), static_cast<int>(l))));
    }
  }
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const physics::Body& body = scene.bodies[b];
    if (body.visual.empty() && body.collision.empty()) continue;
    add(body.visual, body.collision, world.frame_pose(physics::FrameRef::of_body(static_cast<int>(b))));
  }
}

Bounds shape_bounds(const physics::Shape& shape, const physics::Pose& pose) {
  const Vec3& s = shape.size;
  Bounds local;
  switch (shape.type) {
    case physics::ShapeType::Box:
    case physics::ShapeType::Ellipsoid:
      local.add(-s), local.add(s);
      break;
    case physics::ShapeType::Sphere:
      local.add(Vec3::Constant(-s.x())), local.add(Vec3::Constant(s.x()));
      break;
    case physics::ShapeType::Capsule:
      local.add(-Vec3(s.x(), s.x(), s.x() + s.y())), local.add(Vec3(s.x(), s.x(), s.x() + s.y()));
      break;
    case physics::ShapeType::Cylinder:
      local.add(-Vec3(s.x(), s.x(), s.y())), local.add(Vec3(s.x(), s.x(), s.y()));
      break;
    case physics::ShapeType::Plane:
      if (s.x() <= 0 || s.y() <= 0) return {};
      local.add(Vec3(-s.x(), -s.y(), 0)), local.add(Vec3(s.x(), s.y(), 0));
      break;
    case physics::ShapeType::Mesh:
      if (!shape.mesh) return {};
      for (const Vec3& v : shape.mesh->vertices) local.add(v.cwiseProduct(s));
      break;
  }
  Bounds world;
  if (local.empty()) return world;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p((corner & 1) ? local.max.x() : local.min.x(), (corner & 2) ? local.max.y() : local.min.y(),
                 (corner & 4) ? local.max.z() : local.min.z());
    world.add(pose.apply(p));
  }
  return world;
}

}  // namespace detail

Bounds scene_bounds(const physics::World& world, bool with_planes) {
  std::vector<detail::DrawnShape> shapes;
  detail::collect_drawn_shapes(world, shapes);
  Bounds bounds;
  for (const detail::DrawnShape& d : shapes)
    if (with_planes || d.shape->type != physics::ShapeType::Plane) bounds.add(detail::shape_bounds(*d.shape, d.pose));
  return bounds;
}

Camera framing_camera(const physics::World& world, double aspect) {
  Camera camera;
  camera.name = "auto";
  camera.azimuth = 135.0;
  camera.elevation = -25.0;
  Bounds bounds = scene_bounds(world);
  if (bounds.empty()) bounds = scene_bounds(world, true);
  if (bounds.empty()) return camera;  // nothing to frame: the origin from 2 m
  camera.lookat = (bounds.min + bounds.max) / 2;
  const double radius = std::max((bounds.max - bounds.min).norm() / 2, 0.05);
  // The sphere fits both the vertical and the horizontal field of view, with a 10 % margin.
  const double half_vertical = radians(camera.fovy) / 2;
  const double half_horizontal = std::atan(std::tan(half_vertical) * aspect);
  camera.distance = 1.1 * radius / std::sin(std::min(half_vertical, half_horizontal));
  return camera;
}

std::vector<std::string> camera_names(const physics::Scene& scene) {
  std::vector<std::string> names;
  for (const Camera& c : scene.cameras) names.push_back(c.name);
  names.push_back("auto");
  return names;
}

Camera camera_by_name(const physics::World& world, const std::string& name, double aspect) {
  const physics::Scene& scene = world.scene();
  if (name.empty()) return scene.cameras.empty() ? framing_camera(world, aspect) : scene.cameras.front();
  for (const Camera& c : scene.cameras)
    if (c.name == name) return c;
  if (name == "auto") return framing_camera(world, aspect);
  std::string known;
  for (const std::string& n : camera_names(scene)) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown camera '" + name + "' (this scene has: " + known + ")");
}

CameraFrame camera_frame(const Camera& camera) {
  const double ca = std::cos(radians(camera.azimuth)), sa = std::sin(radians(camera.azimuth));
  const double ce = std::cos(radians(camera.elevation)), se = std::sin(radians(camera.elevation));
  CameraFrame f;
  f.forward = Vec3(ce * ca, ce * sa, se);
  f.up = Vec3(-se * ca, -se * sa, ce);
  f.right = f.forward.cross(f.up);
  f.eye = camera.lookat - camera.distance * f.forward;
  return f;
}

Eigen::Matrix4d view_matrix(const Camera& camera) {
  const CameraFrame f = camera_frame(camera);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = f.right.transpose();
  m.block<1, 3>(1, 0) = f.up.transpose();
  m.block<1, 3>(2, 0) = -f.forward.transpose();
  m.block<3, 1>(0, 3) = -(m.block<3, 3>(0, 0) * f.eye);
  return m;
}

Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect, double z_near, double z_far) {
  const double f = 1.0 / std::tan(radians(camera.fovy) / 2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (z_far + z_near) / (z_near - z_far);
  m(2, 3) = 2 * z_far * z_near / (z_near - z_far);
  m(3, 2) = -1;
  return m;
}

std::optional<Eigen::Vector3d> project_to_pixel(const Camera& camera, int width, int height, const Vec3& point) {
  const CameraFrame f = camera_frame(camera);
  const Vec3 d = point - f.eye;
  const double depth = d.dot(f.forward);
  if (depth <= 0) return std::nullopt;
  const double focal = 1.0 / std::tan(radians(camera.fovy) / 2);
  const double aspect = static_cast<double>(width) / height;
  const double ndc_x = focal / aspect * d.dot(f.right) / depth, ndc_y = focal * d.dot(f.up) / depth;
  return Eigen::Vector3d((ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height, depth);
}

}  // namespace goalbench::render
