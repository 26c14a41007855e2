// Scenes with a known layout for the renderer's tests.
#pragma once

#include "goalbench/physics/world.hpp"
#include "goalbench/render/renderer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

namespace goalbench::render::testing {

inline physics::Shape shape(physics::ShapeType type, const physics::Vec3& size, std::array<float, 4> rgba) {
  physics::Shape s;
  s.type = type;
  s.size = size;
  s.rgba = rgba;
  return s;
}

inline physics::Body static_body(const std::string& name, const physics::Vec3& position, const physics::Shape& s) {
  physics::Body b;
  b.name = name;
  b.is_static = true;
  b.pose.position = position;
  b.collision.push_back(s);
  b.visual.push_back(s);
  return b;
}

// A green table: a box of half extents 0.3 x 0.3 x 0.2 standing on z = 0, its top at z = 0.4.
inline physics::Scene table_scene() {
  physics::Scene scene;
  scene.bodies.push_back(static_body("table", physics::Vec3(0, 0, 0.2),
                                     shape(physics::ShapeType::Box, physics::Vec3(0.3, 0.3, 0.2), {0.1f, 0.8f, 0.1f, 1.0f})));
  return scene;
}

// Looking straight down at the origin from 2.2 m up: image right is +x, image up is +y.
inline physics::Camera top_camera() {
  physics::Camera c;
  c.name = "top";
  c.lookat = physics::Vec3(0, 0, 0.2);
  c.distance = 2.0;
  c.azimuth = 90.0;
  c.elevation = -90.0;
  c.fovy = 45.0;
  return c;
}

// A folder of the current test's own, removed before and after it.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("goalbench_render_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(std::hash<std::string>{}(std::filesystem::current_path().string())));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Whether a writer left a temporary (io::AtomicFile's NAME.tmp.XXXXXXXX) in the folder.
inline bool holds_a_temporary(const std::filesystem::path& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

}  // namespace goalbench::render::testing
