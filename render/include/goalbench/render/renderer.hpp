// Off-screen drawing of a physics scene at the poses its world reports: OpenGL 4.5 core through
// OSMesa (llvmpipe, no display, no GPU), one context per process, created on first use and reused.
#pragma once

#include "goalbench/physics/world.hpp"
#include "goalbench/render/image.hpp"

#include <array>
#include <memory>
#include <span>

namespace goalbench::render {

struct RendererOptions {
  int width = 640;
  int height = 480;
  int samples = 4;              // multisample anti-aliasing (1: off; llvmpipe offers up to 4)
  bool shadows = true;          // directional light with a shadow map
  int shadow_map_size = 1024;
  // Where nothing is drawn (RGB in [0, 1]).
  std::array<float, 3> background = {0.70f, 0.78f, 0.87f};
  // Toward the light, world frame (normalised when used).
  physics::Vec3 light_direction = physics::Vec3(0.35, -0.45, 1.0);
  // Drawn at the bottom of the scene when it has no plane of its own.
  bool default_floor = true;
};

class Renderer {
 public:
  // Throws std::invalid_argument for a size of 0 (or beyond the GL limits), naming it, and
  // std::runtime_error if no OpenGL context can be made.
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RendererOptions& options() const { return options_; }
  int width() const { return options_.width; }
  int height() const { return options_.height; }

  // Draws every visual shape of world.scene() (a link or body without visual shapes: its collision
  // shapes) at the world's current poses, then the markers (physics::Marker); translucent shapes (alpha < 1) last,
  // far to near, without shadows. Same world state and camera: the same image, byte for byte.
  Image render(const physics::World& world, const physics::Camera& camera, std::span<const physics::Marker> markers = {});
  void render(const physics::World& world, const physics::Camera& camera, std::span<const physics::Marker> markers,
              Image& out);

 private:
  struct Gl;
  RendererOptions options_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace goalbench::render
