// Cameras: the named views a scene carries (physics::Camera, as data), a default view that frames
// the scene when it has none, and the view and projection matrices of a camera.
#pragma once

#include "goalbench/physics/world.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace goalbench::render {

// A free camera's fields, each replacing the chosen camera's when set (--lookat, --distance, ...).
struct CameraOverrides {
  std::optional<physics::Vec3> lookat;
  std::optional<double> distance;
  std::optional<double> azimuth;
  std::optional<double> elevation;
  std::optional<double> fovy;

  physics::Camera apply(physics::Camera camera) const;
};

// An axis-aligned box in the world frame.
struct Bounds {
  physics::Vec3 min = physics::Vec3::Constant(1e300);
  physics::Vec3 max = physics::Vec3::Constant(-1e300);
  bool empty() const { return (min.array() > max.array()).any(); }
  void add(const physics::Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void add(const Bounds& b) {
    if (!b.empty()) add(b.min), add(b.max);
  }
};

// Bounds of the drawn shapes of the scene at the world's current poses. Planes are left out unless
// `with_planes` (a floor is large and says little about where things are).
Bounds scene_bounds(const physics::World& world, bool with_planes = false);

// A view of the whole scene when it names no camera: the bounds' centre, from a three-quarter view
// above (azimuth 135, elevation -25), far enough that the bounding sphere fits the field of view.
physics::Camera framing_camera(const physics::World& world, double aspect);

// The names `camera_by_name` knows: the scene's cameras, then "auto" (framing_camera).
std::vector<std::string> camera_names(const physics::Scene& scene);

// The scene's camera of that name; "" is the default view (the scene's first camera, else "auto").
// Throws std::invalid_argument naming the camera and listing the known ones.
physics::Camera camera_by_name(const physics::World& world, const std::string& name, double aspect);

// Eye position, forward, up and right unit vectors of a camera (MuJoCo's free-camera convention).
struct CameraFrame {
  physics::Vec3 eye, forward, up, right;
};
CameraFrame camera_frame(const physics::Camera& camera);

// OpenGL-style matrices (column vectors, right-handed, clip z in [-1, 1]).
Eigen::Matrix4d view_matrix(const physics::Camera& camera);
Eigen::Matrix4d projection_matrix(const physics::Camera& camera, double aspect, double z_near, double z_far);

// Where a world point lands in an image of that size: pixel x (left to right), pixel y (top to
// bottom) and the distance along the viewing direction; nullopt behind the camera.
std::optional<Eigen::Vector3d> project_to_pixel(const physics::Camera& camera, int width, int height,
                                                const physics::Vec3& point);

}  // namespace goalbench::render
