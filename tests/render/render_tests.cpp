// The renderer: pixels where a known layout projects, determinism, cameras, every registered task,
// PNG files, captions, and the errors of bad input.
#include "goalbench/render/camera.hpp"
#include "goalbench/render/episode.hpp"
#include "goalbench/render/image.hpp"
#include "goalbench/render/renderer.hpp"
#include "goalbench/tasks/registry.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

namespace goalbench::render {
namespace {

using physics::Marker;
using physics::Vec3;
using testing::TempDir;

constexpr int kW = 160, kH = 120;

RendererOptions small_options() {
  RendererOptions o;
  o.width = kW;
  o.height = kH;
  o.default_floor = false;
  o.background = {0.1f, 0.2f, 0.9f};
  return o;
}

// The background colour of small_options(), as bytes.
constexpr int kBgR = 26, kBgG = 51, kBgB = 230;

bool near_background(const std::array<std::uint8_t, 4>& p) {
  return std::abs(p[0] - kBgR) <= 2 && std::abs(p[1] - kBgG) <= 2 && std::abs(p[2] - kBgB) <= 2;
}

// Where a point lands for top_camera() in a kW x kH image, worked out by hand: the camera looks
// down -z from z = 2.2, image right = +x, image up = +y, vertical field of view 45 degrees.
std::pair<int, int> top_camera_pixel(const Vec3& p) {
  const double depth = 2.2 - p.z();
  const double focal = 1.0 / std::tan(22.5 * std::numbers::pi / 180.0);
  const double aspect = static_cast<double>(kW) / kH;
  const double ndc_x = focal / aspect * p.x() / depth, ndc_y = focal * p.y() / depth;
  return {static_cast<int>((ndc_x + 1) / 2 * kW), static_cast<int>((1 - ndc_y) / 2 * kH)};
}

Marker red_goal(const Vec3& at) {
  Marker m;
  m.pose.position = at;
  m.shape = testing::shape(physics::ShapeType::Sphere, Vec3(0.05, 0, 0), {1.0f, 0.0f, 0.0f, 0.5f});
  m.shape.collides = false;
  return m;
}

TEST(Render, KnownLayoutShowsTheTableTheGoalAndTheBackgroundWhereTheyProject) {
  const auto world = physics::make_world(testing::table_scene());
  Renderer renderer(small_options());
  const Vec3 goal(0.5, 0.3, 0.2);
  const Marker markers[] = {red_goal(goal)};
  const Image image = renderer.render(*world, testing::top_camera(), markers);
  ASSERT_EQ(image.width, kW);
  ASSERT_EQ(image.height, kH);

  // The green table top under the camera centre (lit from above: brighter than its colour).
  const auto centre = image.pixel(kW / 2, kH / 2);
  EXPECT_GT(centre[1], 150) << "table top at the image centre";
  EXPECT_LT(centre[0], 100);
  EXPECT_LT(centre[2], 100);

  // The translucent red sphere at the goal's projection: half red, half the blue behind it.
  const auto [gx, gy] = top_camera_pixel(goal);
  const auto g = image.pixel(gx, gy);
  EXPECT_GT(g[0], kBgR + 60) << "goal marker at (" << gx << ", " << gy << ")";
  EXPECT_LT(g[2], kBgB - 60) << "the marker is drawn over the background, half transparent";
  EXPECT_GT(g[2], 60) << "translucent: the background shows through";
  // The library's own projection agrees with the hand-worked one.
  const auto projected = project_to_pixel(testing::top_camera(), kW, kH, goal);
  ASSERT_TRUE(projected.has_value());
  EXPECT_NEAR((*projected)[0], gx + 0.5, 0.51);
  EXPECT_NEAR((*projected)[1], gy + 0.5, 0.51);
  EXPECT_NEAR((*projected)[2], 2.0, 1e-9);

  // Mirror images of the goal position (the wrong handedness or a flipped image) are background.
  const auto [mx, my] = top_camera_pixel(Vec3(-0.5, 0.3, 0.2));
  EXPECT_TRUE(near_background(image.pixel(mx, my)));
  const auto [fx, fy] = top_camera_pixel(Vec3(0.5, -0.3, 0.2));
  EXPECT_TRUE(near_background(image.pixel(fx, fy)));
  // Where nothing is: the background colour.
  EXPECT_TRUE(near_background(image.pixel(kW - 5, 5)));
  EXPECT_TRUE(near_background(image.pixel(5, kH - 5)));
  // The table's edge: inside at x = 0.28, outside at x = 0.32 (top at z = 0.4).
  const auto [ix, iy] = top_camera_pixel(Vec3(0.27, 0, 0.4));
  const auto [ox, oy] = top_camera_pixel(Vec3(0.33, 0, 0.4));
  EXPECT_GT(image.pixel(ix, iy)[1], 150);
  EXPECT_TRUE(near_background(image.pixel(ox, oy)));
}

TEST(Render, AnOpaqueMarkerHidesWhatIsBehindItAndTheMarkerAloneChangesThePicture) {
  const auto world = physics::make_world(testing::table_scene());
  Renderer renderer(small_options());
  Marker blue_cube;
  blue_cube.pose.position = Vec3(0, 0, 0.5);
  blue_cube.shape = testing::shape(physics::ShapeType::Box, Vec3(0.05, 0.05, 0.05), {0.9f, 0.9f, 0.0f, 1.0f});
  const Marker markers[] = {blue_cube};
  const Image with = renderer.render(*world, testing::top_camera(), markers);
  const Image without = renderer.render(*world, testing::top_camera());
  const auto c = with.pixel(kW / 2, kH / 2);
  EXPECT_GT(c[0], 150);
  EXPECT_GT(c[1], 150);
  EXPECT_LT(c[2], 80) << "the yellow cube covers the green table at the centre";
  EXPECT_GT(without.pixel(kW / 2, kH / 2)[1], 150);
  EXPECT_LT(without.pixel(kW / 2, kH / 2)[0], 100);
  EXPECT_EQ(with.pixel(5, 5), without.pixel(5, 5));
}

TEST(Render, AFloatingBoxCastsAShadowAwayFromTheLight) {
  physics::Scene scene;
  scene.bodies.push_back(testing::static_body(
      "floor", Vec3::Zero(), testing::shape(physics::ShapeType::Plane, Vec3(2, 2, 1), {0.6f, 0.6f, 0.6f, 1.0f})));
  scene.bodies.push_back(testing::static_body(
      "box", Vec3(0, 0, 0.5), testing::shape(physics::ShapeType::Box, Vec3(0.1, 0.1, 0.1), {0.8f, 0.2f, 0.2f, 1.0f})));
  const auto world = physics::make_world(scene);
  RendererOptions options = small_options();
  options.light_direction = Vec3(1, 0, 1);  // from +x, 45 degrees up: the shadow falls 0.5 m towards -x
  Renderer with_shadows(options);
  options.shadows = false;
  Renderer without_shadows(options);
  physics::Camera camera = testing::top_camera();
  camera.lookat = Vec3(0, 0, 0.2);
  const Image shadowed = with_shadows.render(*world, camera), plain = without_shadows.render(*world, camera);
  auto luminance = [](const std::array<std::uint8_t, 4>& p) { return 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2]; };
  const auto [sx, sy] = top_camera_pixel(Vec3(-0.5, 0.04, 0.0));
  EXPECT_LT(luminance(shadowed.pixel(sx, sy)), 0.8 * luminance(plain.pixel(sx, sy))) << "in the box's shadow";
  const auto [lx, ly] = top_camera_pixel(Vec3(0.5, 0.04, 0.0));
  EXPECT_NEAR(luminance(shadowed.pixel(lx, ly)), luminance(plain.pixel(lx, ly)), 3.0) << "in the light";
}

TEST(Render, TheSameStateRendersToTheSameImage) {
  auto env = tasks::make_env("FetchPush-v1");
  env->reset(3);
  RendererOptions options;
  options.width = 96;
  options.height = 72;
  Renderer renderer(options);
  const physics::Camera camera = camera_by_name(env->world(), "", 96.0 / 72);
  Image first, other, again, moved, restored;
  render_env_frame(renderer, *env, camera, first);
  render_env_frame(renderer, *env, camera_by_name(env->world(), "top", 96.0 / 72), other);
  render_env_frame(renderer, *env, camera, again);
  EXPECT_NE(first, other);
  EXPECT_EQ(first, again) << "byte for byte";

  const tasks::EnvState saved = env->save_state();
  const auto policy = tasks::make_random_policy(env->spec().action_dim);
  policy->reset(1);
  tasks::Observation obs = env->observe();
  for (int i = 0; i < 5; ++i) obs = env->step(policy->act(obs)).observation;
  render_env_frame(renderer, *env, camera, moved);
  EXPECT_NE(first, moved) << "the arm moved";
  env->restore_state(saved);
  render_env_frame(renderer, *env, camera, restored);
  EXPECT_EQ(first, restored);
  // A second renderer of the same options draws the same.
  Renderer second(options);
  Image from_second;
  render_env_frame(second, *env, camera, from_second);
  EXPECT_EQ(first, from_second);
}

TEST(Render, EveryRegisteredTaskRendersANonBlankFirstFrame) {
  RendererOptions options;
  options.width = 96;
  options.height = 72;
  options.background = {0.1f, 0.2f, 0.9f};
  Renderer renderer(options);
  const std::vector<std::string> ids = tasks::task_ids();
  ASSERT_FALSE(ids.empty());
  for (const std::string& id : ids) {
    SCOPED_TRACE(id);
    auto env = tasks::make_env(id);
    env->reset(0);
    Image image;
    ASSERT_NO_THROW(render_env_frame(renderer, *env, camera_by_name(env->world(), "", 96.0 / 72), image));
    std::set<std::uint32_t> colours;
    int not_background = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const auto p = image.pixel(x, y);
        colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
        not_background += near_background(p) ? 0 : 1;
      }
    EXPECT_GT(not_background, image.width * image.height / 5) << "a fifth of the picture is the scene";
    EXPECT_GT(colours.size(), 30u) << "shading, not a flat fill";
    EXPECT_GT(default_frame_rate(*env), 0.0);
    // Every named camera of the task draws too.
    for (const std::string& name : camera_names(env->world().scene())) {
      Image view;
      EXPECT_NO_THROW(render_env_frame(renderer, *env, camera_by_name(env->world(), name, 96.0 / 72), view)) << name;
    }
  }
}

TEST(Cameras, FetchNamesItsViewsAndTheDefaultIsTheReferenceViewerSetup) {
  auto env = tasks::make_env("FetchPush-v1");
  const auto names = camera_names(env->world().scene());
  for (const char* name : {"default", "front", "side", "top", "auto"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  const physics::Camera d = camera_by_name(env->world(), "", 4.0 / 3);
  EXPECT_EQ(d.name, "default");
  EXPECT_DOUBLE_EQ(d.distance, 2.5);
  EXPECT_DOUBLE_EQ(d.azimuth, 132.0);
  EXPECT_DOUBLE_EQ(d.elevation, -14.0);
  // It looks at the gripper's start (the reference's lookat: the gripper body at reset).
  env->reset(0);
  const auto& fetch_obs = env->observe().observation;
  // (The camera is set when the scene is built, from the settling target, which the soft weld
  // reaches to within centimetres.)
  EXPECT_LT((d.lookat - Vec3(fetch_obs[0], fetch_obs[1], fetch_obs[2])).norm(), 0.1);
}

TEST(Cameras, MuJoCoFreeCameraConvention) {
  physics::Camera c;
  c.lookat = Vec3(1, 2, 3);
  c.distance = 2;
  c.azimuth = 90;
  c.elevation = 0;
  const CameraFrame f = camera_frame(c);
  EXPECT_TRUE(f.forward.isApprox(Vec3(0, 1, 0), 1e-12));  // azimuth 90: looking along +y
  EXPECT_TRUE(f.up.isApprox(Vec3(0, 0, 1), 1e-12));
  EXPECT_TRUE(f.eye.isApprox(Vec3(1, 0, 3), 1e-12));
  EXPECT_TRUE(f.right.isApprox(Vec3(1, 0, 0), 1e-12));
  c.elevation = -30;  // looking down: the eye is above the point
  EXPECT_NEAR(camera_frame(c).eye.z(), 3 + 2 * std::sin(30 * std::numbers::pi / 180), 1e-12);
  CameraOverrides o;
  o.azimuth = 10;
  o.lookat = Vec3(0, 0, 0);
  const physics::Camera changed = o.apply(c);
  EXPECT_EQ(changed.azimuth, 10);
  EXPECT_EQ(changed.elevation, -30);
  EXPECT_TRUE(changed.lookat.isZero());
}

TEST(Cameras, TheFramingCameraSeesTheWholeSceneWhenTheSceneNamesNoCamera) {
  physics::Scene scene = testing::table_scene();
  scene.bodies.push_back(testing::static_body(
      "post", Vec3(1.0, -0.5, 0.5), testing::shape(physics::ShapeType::Cylinder, Vec3(0.05, 0.5, 0), {1, 1, 1, 1})));
  const auto world = physics::make_world(scene);
  const physics::Camera c = camera_by_name(*world, "", 4.0 / 3);
  EXPECT_EQ(c.name, "auto");
  const Bounds b = scene_bounds(*world);
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p(corner & 1 ? b.max.x() : b.min.x(), corner & 2 ? b.max.y() : b.min.y(), corner & 4 ? b.max.z() : b.min.z());
    const auto px = project_to_pixel(c, 640, 480, p);
    ASSERT_TRUE(px.has_value());
    EXPECT_GE((*px)[0], 0);
    EXPECT_LE((*px)[0], 640);
    EXPECT_GE((*px)[1], 0);
    EXPECT_LE((*px)[1], 480);
  }
  EXPECT_NEAR(b.max.z(), 1.0, 1e-9);
  EXPECT_NEAR(b.min.x(), -0.3, 1e-9);
}

TEST(Png, WritesTheTopRowFirstAndReadsBack) {
  TempDir dir;
  Image image(4, 3);
  for (int x = 0; x < 4; ++x) {
    image.rgba[x * 4 + 0] = 255;                      // top row red
    image.rgba[(2 * 4 + x) * 4 + 2] = 255;            // bottom row blue
    image.rgba[x * 4 + 3] = image.rgba[(2 * 4 + x) * 4 + 3] = 255;
  }
  write_png(dir / "t.png", image);
  EXPECT_FALSE(testing::holds_a_temporary(dir.path()));
  const Image back = read_png(dir / "t.png");
  ASSERT_EQ(back.width, 4);
  ASSERT_EQ(back.height, 3);
  EXPECT_EQ(back.pixel(1, 0), (std::array<std::uint8_t, 4>{255, 0, 0, 255}));
  EXPECT_EQ(back.pixel(2, 2), (std::array<std::uint8_t, 4>{0, 0, 255, 255}));
  EXPECT_EQ(back.pixel(3, 1), (std::array<std::uint8_t, 4>{0, 0, 0, 255}));
}

TEST(Png, ARenderedFrameRoundTripsAndIsTheRightWayUp) {
  // The table scene seen with the goal above-right of the centre: after writing and reading back
  // the marker is still in the upper half of the picture (the GL rows come bottom first).
  TempDir dir;
  const auto world = physics::make_world(testing::table_scene());
  Renderer renderer(small_options());
  const Marker markers[] = {red_goal(Vec3(0.5, 0.3, 0.2))};
  const Image image = renderer.render(*world, testing::top_camera(), markers);
  write_png(dir / "f.png", image);
  const Image back = read_png(dir / "f.png");
  EXPECT_EQ(back, image);
  const auto [gx, gy] = top_camera_pixel(Vec3(0.5, 0.3, 0.2));
  EXPECT_LT(gy, kH / 2);
  EXPECT_GT(back.pixel(gx, gy)[0], kBgR + 60);
}

TEST(Caption, DrawsWhiteTextOnADarkBandAtTheTopOnly) {
  Image image(320, 240);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = 128;
  const Image before = image;
  draw_caption(image, "FetchPush-v1   step 3/50");
  int white = 0, darker = 0;
  for (int y = 0; y < 18; ++y)
    for (int x = 0; x < 320; ++x) {
      const auto p = image.pixel(x, y);
      white += p[0] == 255 ? 1 : 0;
      darker += p[0] < 128 ? 1 : 0;
    }
  EXPECT_GT(white, 50);
  EXPECT_GT(darker, 2000);
  for (int y = 40; y < 240; ++y) EXPECT_EQ(image.pixel(100, y), before.pixel(100, y));
}

// A sink that keeps count, for the episode loop.
class CountingSink final : public FrameSink {
 public:
  void write(const Image& frame) override {
    ++frames_;
    last_ = frame;
  }
  void finish() override { finished_ = true; }
  int frames() const override { return frames_; }
  std::string describe() const override { return "counting"; }
  Image last_;
  bool finished_ = false;

 private:
  int frames_ = 0;
};

TEST(Episodes, OneFramePerResetAndPerStepWithTheCaption) {
  auto env = tasks::make_env("FetchReach-v1");
  const auto policy = tasks::make_zero_policy(env->spec().action_dim);
  RendererOptions options;
  options.width = 64;
  options.height = 48;
  Renderer renderer(options);
  EpisodeRenderOptions episode;
  episode.episodes = 2;
  CountingSink sink;
  const auto summaries = render_episodes(*env, *policy, renderer, episode, sink);
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(sink.frames(), summaries[0].length + summaries[1].length + 2);
  EXPECT_EQ(summaries[0].length, env->spec().max_episode_steps);
  EXPECT_FALSE(sink.finished_) << "the caller finishes the sink";
  EXPECT_NEAR(default_frame_rate(*env), 25.0, 1e-9);
  // With and without the caption differ only in the band at the top.
  episode.episodes = 1;
  CountingSink captioned, plain;
  render_episodes(*env, *policy, renderer, episode, captioned);
  episode.overlay = false;
  render_episodes(*env, *policy, renderer, episode, plain);
  EXPECT_EQ(plain.frames(), captioned.frames());
  EXPECT_NE(plain.last_, captioned.last_);
  for (int y = 20; y < 48; ++y)
    for (int x = 0; x < 64; x += 7) EXPECT_EQ(plain.last_.pixel(x, y), captioned.last_.pixel(x, y));
}

TEST(BadInput, ASizeOfZeroIsRefusedNamingTheSize) {
  RendererOptions o;
  o.width = 0;
  try {
    Renderer r(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0x480"), std::string::npos) << e.what();
  }
  o.width = 64;
  o.height = 0;
  EXPECT_THROW(Renderer{o}, std::invalid_argument);
}

TEST(BadInput, AnUnknownCameraIsRefusedListingTheKnownOnesBeforeAnyFrame) {
  auto env = tasks::make_env("FetchPush-v1");
  try {
    camera_by_name(env->world(), "behind", 1.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'behind'"), std::string::npos) << m;
    EXPECT_NE(m.find("default, front, side, top, auto"), std::string::npos) << m;
  }
  const auto policy = tasks::make_zero_policy(env->spec().action_dim);
  RendererOptions options;
  options.width = 32;
  options.height = 24;
  Renderer renderer(options);
  EpisodeRenderOptions episode;
  episode.camera = "behind";
  CountingSink sink;
  EXPECT_THROW(render_episodes(*env, *policy, renderer, episode, sink), std::invalid_argument);
  EXPECT_EQ(sink.frames(), 0);
}

TEST(BadInput, AnUnwritablePngPathFailsNamingItAndLeavesNoFile) {
  TempDir dir;
  { std::ofstream(dir / "plain_file") << "x"; }
  const auto path = dir / "plain_file" / "frame.png";  // a folder that is a file
  try {
    write_png(path, Image(4, 4));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_frame_sink((dir / "plain_file").string() + "/frames/", 4, 4, 25), std::runtime_error);
  EXPECT_THROW(open_frame_sink((dir / "video.avi").string(), 4, 4, 25), std::invalid_argument);
  EXPECT_THROW(open_frame_sink((dir / "frames/").string(), 0, 4, 25), std::invalid_argument);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1)
      << "only the plain file";
}

}  // namespace
}  // namespace goalbench::render
