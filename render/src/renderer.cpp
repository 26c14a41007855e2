#include "goalbench/render/renderer.hpp"

#include "drawn_shapes.hpp"
#include "geometry.hpp"
#include "gl.hpp"
#include "goalbench/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace goalbench::render {

using physics::Pose;
using physics::Shape;
using physics::ShapeType;
using physics::Vec3;
using detail::check_gl;

namespace {

constexpr int kSphereSlices = 32, kSphereStacks = 20, kCylinderSlices = 36;
constexpr float kCheckerSize = 0.25f;  // floor tiles, metres
constexpr double kUnboundedPlaneHalfSize = 20.0;

// Lighting per vertex (Gouraud): on llvmpipe the fragment shader is a third of a frame's cost,
// and the primitives are tessellated finely enough (flat faces are exact). A key light, a sky fill
// from above and a little light from the camera so that sides away from the key light stay
// readable; a surface seen from behind is lit on the side that faces the camera.
const char* kSceneVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
uniform mat4 u_light_view_projection;
uniform vec3 u_light_direction;
uniform vec3 u_eye;
out vec2 v_floor;      // world x, y: the checker of floors
out vec4 v_light;      // position in the shadow map's clip space
out float v_fill;      // light that shadows do not block
out float v_key;       // the key light, before its shadow
out float v_specular;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  vec3 n = normalize(u_normal_matrix * a_normal);
  vec3 to_eye = normalize(u_eye - world.xyz);
  if (dot(n, to_eye) < 0.0) n = -n;
  float diffuse = max(dot(n, u_light_direction), 0.0);
  vec3 halfway = normalize(u_light_direction + to_eye);
  v_specular = diffuse > 0.0 ? 0.22 * pow(max(dot(n, halfway), 0.0), 48.0) : 0.0;
  v_key = 0.62 * diffuse;
  v_fill = 0.28 + 0.12 * max(n.z, 0.0) + 0.10 * max(dot(n, to_eye), 0.0);
  v_floor = world.xy;
  v_light = u_light_view_projection * world;
  gl_Position = u_view_projection * world;
}
)";

// The shadow lookup: one linear-filtered compare (a 2x2-texel soft edge). Two programs, with and
// without shadows, chosen by a #define, not a uniform branch: llvmpipe runs both sides of a branch.
const char* kSceneFragmentShader = R"(
in vec2 v_floor;
in vec4 v_light;
in float v_fill;
in float v_key;
in float v_specular;
uniform vec4 u_color;
uniform int u_checker;
uniform float u_checker_size;
uniform sampler2DShadow u_shadow_map;
out vec4 frag_color;
void main() {
#ifdef SHADOWS
  // Beyond the map (a floor reaching past the shadow frustum) is lit: the border is at depth 1.
  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
  float lit = texture(u_shadow_map, vec3(p.xy, min(p.z, 1.0)));
#else
  float lit = 1.0;
#endif
  vec3 base = u_color.rgb;
  if (u_checker == 1) {
    vec2 tile = floor(v_floor / u_checker_size);
    base *= mod(tile.x + tile.y, 2.0) < 0.5 ? 1.0 : 0.82;
  }
  frag_color = vec4(base * (v_fill + v_key * lit) + vec3(v_specular * lit), u_color.a);
}
)";

const char* kDepthVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_light_view_projection;
void main() { gl_Position = u_light_view_projection * u_model * vec4(a_position, 1.0); }
)";

const char* kDepthFragmentShader = R"(#version 330 core
void main() {}
)";

GLuint compile(GLenum type, const char* source, const char* what) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("OpenGL: cannot compile the ") + what + " shader: " + log);
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment, const char* what) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, what), fs = compile(GL_FRAGMENT_SHADER, fragment, what);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("OpenGL: cannot link the ") + what + " program: " + log);
  }
  return program;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
};

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

Eigen::Matrix4d look_at(const Vec3& eye, const Vec3& target, const Vec3& up_hint) {
  const Vec3 f = (target - eye).normalized();
  const Vec3 r = f.cross(up_hint).normalized();
  const Vec3 u = r.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = r.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m.block<3, 1>(0, 3) = -(m.block<3, 3>(0, 0) * eye);
  return m;
}

Eigen::Matrix4d orthographic(double half_width, double z_near, double z_far) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = m(1, 1) = 1.0 / half_width;
  m(2, 2) = -2.0 / (z_far - z_near);
  m(2, 3) = -(z_far + z_near) / (z_far - z_near);
  return m;
}

}  // namespace

struct Renderer::Gl {
  struct SceneUniforms {
    GLint model, normal_matrix, view_projection, light_view_projection, color, light_direction, eye, checker,
        checker_size, shadow_map;
  };
  struct Draw {
    const GpuMesh* mesh;
    // Plain arrays, not Eigen types: those need 64-byte alignment with AVX-512, which standard
    // algorithms' temporary buffers do not give.
    std::array<float, 16> model;        // column-major
    std::array<float, 9> normal_matrix;  // column-major
    std::array<float, 4> rgba;
    bool checker;
    double depth;  // along the viewing direction, for sorting translucent draws
    int order = 0;
  };

  GLuint scene_program = 0, depth_program = 0;
  SceneUniforms u{};
  GLint depth_model = -1, depth_light_view_projection = -1;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;
  GLuint shadow_fbo = 0, shadow_texture = 0;
  int samples = 1;

  GpuMesh box, sphere, cylinder, plane;
  std::map<std::pair<double, double>, GpuMesh> capsules;
  // Keyed by the mesh; holding a reference keeps the address from being reused by another mesh.
  std::map<const physics::Mesh*, std::pair<std::shared_ptr<const physics::Mesh>, GpuMesh>> meshes;

  std::vector<detail::DrawnShape> drawn;
  std::vector<Draw> opaque, translucent;
  std::vector<std::uint8_t> readback;

  static GpuMesh upload(const detail::TriangleList& triangles) {
    GpuMesh m;
    glGenVertexArrays(1, &m.vao);
    glGenBuffers(1, &m.vbo);
    glBindVertexArray(m.vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(detail::Vertex)),
                 triangles.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(detail::Vertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(detail::Vertex),
                          reinterpret_cast<const void*>(offsetof(detail::Vertex, normal)));
    glBindVertexArray(0);
    m.count = static_cast<GLsizei>(triangles.size());
    return m;
  }
  static void release(GpuMesh& m) {
    if (m.vbo) glDeleteBuffers(1, &m.vbo);
    if (m.vao) glDeleteVertexArrays(1, &m.vao);
    m = {};
  }

  // The tessellation of a shape and the scale that sizes it.
  std::pair<const GpuMesh*, Vec3> geometry(const Shape& shape) {
    const Vec3& s = shape.size;
    switch (shape.type) {
      case ShapeType::Box: return {&box, s};
      case ShapeType::Sphere: return {&sphere, Vec3::Constant(s.x())};
      case ShapeType::Ellipsoid: return {&sphere, s};
      case ShapeType::Cylinder: return {&cylinder, Vec3(s.x(), s.x(), s.y())};
      case ShapeType::Plane:
        return {&plane, Vec3(s.x() > 0 ? s.x() : kUnboundedPlaneHalfSize, s.y() > 0 ? s.y() : kUnboundedPlaneHalfSize, 1)};
      case ShapeType::Capsule: {
        auto [it, fresh] = capsules.try_emplace({s.x(), s.y()});
        if (fresh) it->second = upload(detail::capsule(s.x(), s.y(), kSphereSlices, kSphereStacks));
        return {&it->second, Vec3::Ones()};
      }
      case ShapeType::Mesh: {
        if (!shape.mesh) throw std::invalid_argument("render: mesh shape '" + shape.name + "' has no mesh");
        auto [it, fresh] = meshes.try_emplace(shape.mesh.get());
        if (fresh) it->second = {shape.mesh, upload(detail::mesh_triangles(*shape.mesh))};
        return {&it->second.second, s};
      }
    }
    throw std::logic_error("render: unknown shape type");
  }

  void add_draw(const Shape& shape, const Pose& pose, const CameraFrame& view) {
    auto [mesh, scale] = geometry(shape);
    if (mesh->count == 0) return;
    Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
    const Eigen::Matrix3d linear = pose.orientation.toRotationMatrix() * scale.asDiagonal();
    model.block<3, 3>(0, 0) = linear;
    model.block<3, 1>(0, 3) = pose.position;
    Draw d{mesh, {}, {}, shape.rgba, shape.type == ShapeType::Plane, (pose.position - view.eye).dot(view.forward)};
    Eigen::Map<Eigen::Matrix4f>(d.model.data()) = model.cast<float>();
    Eigen::Map<Eigen::Matrix3f>(d.normal_matrix.data()) = linear.inverse().transpose().cast<float>();
    (shape.rgba[3] < 0.999f ? translucent : opaque).push_back(d);
  }
};

Renderer::Renderer(const RendererOptions& options) : options_(options) {
  if (options.width <= 0 || options.height <= 0)
    throw std::invalid_argument("render: image size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " (width and height must be at least 1)");
  detail::GlContext& context = detail::GlContext::instance();
  if (options.width > context.max_size() || options.height > context.max_size())
    throw std::invalid_argument("render: image size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " is beyond this OpenGL's limit of " +
                                std::to_string(context.max_size()));
  if (options.shadows && options.shadow_map_size <= 0)
    throw std::invalid_argument("render: shadow map size " + std::to_string(options.shadow_map_size));
  auto lock = context.make_current();
  gl_ = std::make_unique<Gl>();
  Gl& g = *gl_;
  g.samples = std::clamp(options.samples, 1, context.max_samples());

  const std::string fragment =
      std::string("#version 330 core\n") + (options.shadows ? "#define SHADOWS 1\n" : "") + kSceneFragmentShader;
  g.scene_program = link(kSceneVertexShader, fragment.c_str(), "scene");
  g.depth_program = link(kDepthVertexShader, kDepthFragmentShader, "shadow depth");
  auto loc = [&](const char* name) { return glGetUniformLocation(g.scene_program, name); };
  g.u = {loc("u_model"),       loc("u_normal_matrix"), loc("u_view_projection"), loc("u_light_view_projection"),
         loc("u_color"),       loc("u_light_direction"), loc("u_eye"),           loc("u_checker"),
         loc("u_checker_size"), loc("u_shadow_map")};
  g.depth_model = glGetUniformLocation(g.depth_program, "u_model");
  g.depth_light_view_projection = glGetUniformLocation(g.depth_program, "u_light_view_projection");

  // Multisampled colour and depth; resolved into a single-sample colour buffer that is read back.
  glGenFramebuffers(1, &g.msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glGenRenderbuffers(1, &g.msaa_color);
  glBindRenderbuffer(GL_RENDERBUFFER, g.msaa_color);
  // One sample: a plain buffer (0), read back directly without a resolve.
  const GLsizei storage_samples = g.samples > 1 ? g.samples : 0;
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, storage_samples, GL_RGBA8, options.width, options.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.msaa_color);
  glGenRenderbuffers(1, &g.msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, g.msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, storage_samples, GL_DEPTH_COMPONENT24, options.width, options.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.msaa_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: the multisample framebuffer is incomplete");
  glGenFramebuffers(1, &g.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolve_fbo);
  glGenRenderbuffers(1, &g.resolve_color);
  glBindRenderbuffer(GL_RENDERBUFFER, g.resolve_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, options.width, options.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.resolve_color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: the resolve framebuffer is incomplete");

  if (options.shadows) {
    glGenTextures(1, &g.shadow_texture);
    glBindTexture(GL_TEXTURE_2D, g.shadow_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, options.shadow_map_size, options.shadow_map_size, 0,
                 GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    const float far_depth[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, far_depth);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &g.shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.shadow_texture, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: the shadow framebuffer is incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  g.box = Gl::upload(detail::unit_box());
  g.sphere = Gl::upload(detail::unit_sphere(kSphereSlices, kSphereStacks));
  g.cylinder = Gl::upload(detail::unit_cylinder(kCylinderSlices));
  g.plane = Gl::upload(detail::unit_plane());
  check_gl("the renderer's set-up");
}

Renderer::~Renderer() {
  if (!gl_) return;
  try {
    auto lock = detail::GlContext::instance().make_current();
    Gl& g = *gl_;
    for (GpuMesh* m : {&g.box, &g.sphere, &g.cylinder, &g.plane}) Gl::release(*m);
    for (auto& [key, m] : g.capsules) Gl::release(m);
    for (auto& [key, m] : g.meshes) Gl::release(m.second);
    const GLuint framebuffers[] = {g.msaa_fbo, g.resolve_fbo, g.shadow_fbo};
    glDeleteFramebuffers(3, framebuffers);
    const GLuint renderbuffers[] = {g.msaa_color, g.msaa_depth, g.resolve_color};
    glDeleteRenderbuffers(3, renderbuffers);
    if (g.shadow_texture) glDeleteTextures(1, &g.shadow_texture);
    glDeleteProgram(g.scene_program);
    glDeleteProgram(g.depth_program);
  } catch (...) {
    // Nothing to do: the context is gone or cannot be made current; the process owns the memory.
  }
}

Image Renderer::render(const physics::World& world, const physics::Camera& camera,
                       std::span<const physics::Marker> markers) {
  Image image;
  render(world, camera, markers, image);
  return image;
}

void Renderer::render(const physics::World& world, const physics::Camera& camera,
                      std::span<const physics::Marker> markers, Image& out) {
  if (!(camera.distance > 0) || !(camera.fovy > 0 && camera.fovy < 180))
    throw std::invalid_argument("render: camera '" + camera.name + "' needs distance > 0 and 0 < fovy < 180 (got " +
                                std::to_string(camera.distance) + ", " + std::to_string(camera.fovy) + ")");
  const int width = options_.width, height = options_.height;
  auto lock = detail::GlContext::instance().make_current();
  Gl& g = *gl_;
  const CameraFrame view = camera_frame(camera);

  // What to draw, and where everything is.
  detail::collect_drawn_shapes(world, g.drawn);
  g.opaque.clear();
  g.translucent.clear();
  Bounds bounds;
  bool has_plane = false;
  for (const detail::DrawnShape& d : g.drawn) {
    g.add_draw(*d.shape, d.pose, view);
    has_plane = has_plane || d.shape->type == ShapeType::Plane;
    if (d.shape->type != ShapeType::Plane) bounds.add(detail::shape_bounds(*d.shape, d.pose));
  }
  for (const physics::Marker& m : markers) {
    const Pose pose = m.pose * m.shape.local;
    g.add_draw(m.shape, pose, view);
    bounds.add(detail::shape_bounds(m.shape, pose));
  }
  if (bounds.empty()) bounds.add(Vec3::Zero());
  Shape floor;
  if (!has_plane && options_.default_floor) {
    // A floor under everything, reaching well past it.
    floor.type = ShapeType::Plane;
    const double extent = std::max(2.0, 3.0 * (bounds.max - bounds.min).head<2>().maxCoeff());
    floor.size = Vec3(extent, extent, 1);
    floor.rgba = {0.52f, 0.54f, 0.57f, 1.0f};
    Pose at;
    at.position = Vec3((bounds.min.x() + bounds.max.x()) / 2, (bounds.min.y() + bounds.max.y()) / 2,
                       std::min(0.0, bounds.min.z()));
    g.add_draw(floor, at, view);
    bounds.add(at.position);
  }
  for (const detail::DrawnShape& d : g.drawn)
    if (d.shape->type == ShapeType::Plane) bounds.add(detail::shape_bounds(*d.shape, d.pose));

  const Vec3 centre = (bounds.min + bounds.max) / 2;
  const double radius = std::max((bounds.max - bounds.min).norm() / 2, 0.01);
  const double to_centre = (centre - view.eye).norm();
  const double z_far = to_centre + radius + 0.1;
  const double z_near = std::max(z_far / 5000.0, to_centre - radius - 0.1);
  const Eigen::Matrix4f view_projection =
      to_float(projection_matrix(camera, static_cast<double>(width) / height, z_near, z_far) * view_matrix(camera));

  // The shadow map: an orthographic view along the light that holds the bounds' sphere. Only
  // opaque solids cast shadows (floors receive them).
  const Vec3 light = options_.light_direction.normalized();
  const Vec3 up_hint = std::abs(light.z()) > 0.99 ? Vec3::UnitY() : Vec3::UnitZ();
  const Eigen::Matrix4f light_view_projection =
      to_float(orthographic(radius, 0.01, 4 * radius + 0.02) * look_at(centre + light * (2 * radius + 0.01), centre, up_hint));
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  if (options_.shadows) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    glViewport(0, 0, options_.shadow_map_size, options_.shadow_map_size);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 4.0f);
    glUseProgram(g.depth_program);
    glUniformMatrix4fv(g.depth_light_view_projection, 1, GL_FALSE, light_view_projection.data());
    for (const Gl::Draw& d : g.opaque) {
      if (d.checker) continue;
      glUniformMatrix4fv(g.depth_model, 1, GL_FALSE, d.model.data());
      glBindVertexArray(d.mesh->vao);
      glDrawArrays(GL_TRIANGLES, 0, d.mesh->count);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  // The picture: background, opaque shapes, then translucent ones far to near.
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glViewport(0, 0, width, height);
  // A clear, not a drawn gradient: on llvmpipe a full-screen pass costs as much as the scene.
  const auto& bg = options_.background;
  glClearColor(bg[0], bg[1], bg[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  glUseProgram(g.scene_program);
  glUniformMatrix4fv(g.u.view_projection, 1, GL_FALSE, view_projection.data());
  glUniformMatrix4fv(g.u.light_view_projection, 1, GL_FALSE, light_view_projection.data());
  const Eigen::Vector3f light_f = light.cast<float>(), eye_f = view.eye.cast<float>();
  glUniform3fv(g.u.light_direction, 1, light_f.data());
  glUniform3fv(g.u.eye, 1, eye_f.data());
  glUniform1f(g.u.checker_size, kCheckerSize);
  glUniform1i(g.u.shadow_map, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.shadow_texture);
  auto draw = [&](const Gl::Draw& d) {
    glUniformMatrix4fv(g.u.model, 1, GL_FALSE, d.model.data());
    glUniformMatrix3fv(g.u.normal_matrix, 1, GL_FALSE, d.normal_matrix.data());
    glUniform4fv(g.u.color, 1, d.rgba.data());
    glUniform1i(g.u.checker, d.checker ? 1 : 0);
    glBindVertexArray(d.mesh->vao);
    glDrawArrays(GL_TRIANGLES, 0, d.mesh->count);
  };
  for (const Gl::Draw& d : g.opaque) draw(d);
  if (!g.translucent.empty()) {
    // Equal depths keep their order (std::sort on the draw order as the tie-break: no buffer).
    for (std::size_t i = 0; i < g.translucent.size(); ++i) g.translucent[i].order = static_cast<int>(i);
    std::sort(g.translucent.begin(), g.translucent.end(), [](const Gl::Draw& a, const Gl::Draw& b) {
      return a.depth != b.depth ? a.depth > b.depth : a.order < b.order;
    });
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);  // the near side only: a translucent sphere looks like one
    glCullFace(GL_BACK);
    for (const Gl::Draw& d : g.translucent) draw(d);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // Resolve the samples and read the pixels back, bottom row first, into a top-first image.
  if (g.samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  g.readback.resize(row * height);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, g.readback.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  check_gl("rendering a frame");
  out.width = width;
  out.height = height;
  out.rgba.resize(row * height);
  for (int y = 0; y < height; ++y)
    std::memcpy(&out.rgba[static_cast<std::size_t>(y) * row], &g.readback[static_cast<std::size_t>(height - 1 - y) * row], row);
}

}  // namespace goalbench::render
