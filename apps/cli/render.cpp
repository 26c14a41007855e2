// goalbench render: episodes of a task with a policy, as an MP4 video or a folder of PNG frames.
#include "commands.hpp"

#include "goalbench/physics/world.hpp"
#include "goalbench/render/episode.hpp"
#include "goalbench/tasks/registry.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace goalbench::cli {

namespace {

render::CameraOverrides camera_overrides(const FreeCameraOptions& o) {
  render::CameraOverrides c;
  if (o.lookat.size() == 3) c.lookat = physics::Vec3(o.lookat[0], o.lookat[1], o.lookat[2]);
  else if (!o.lookat.empty()) throw UsageError("--lookat needs three numbers X,Y,Z");
  c.distance = o.distance;
  c.azimuth = o.azimuth;
  c.elevation = o.elevation;
  return c;
}

}  // namespace

int run_render(const RenderCommandOptions& o, std::ostream& out, std::ostream& err) {
  (void)err;
  tasks::EnvOptions env_options;
  env_options.backend = o.backend.empty() ? physics::backend_names().front() : o.backend;
  const auto env = tasks::make_env(o.task, env_options);
  const tasks::TaskSpec& spec = env->spec();

  const std::unique_ptr<tasks::Policy> policy = make_policy(o.policy, spec);

  render::EpisodeRenderOptions episode_options;
  episode_options.episodes = o.episodes;
  episode_options.seed = o.seed;
  episode_options.camera = o.camera;
  episode_options.camera_overrides = camera_overrides(o.free_camera);
  episode_options.overlay = !o.no_overlay;
  // Checked before any file is opened or any frame drawn: the camera exists in this task's scene.
  if (!o.camera.empty()) (void)render::camera_by_name(env->world(), o.camera, static_cast<double>(o.width) / std::max(o.height, 1));

  render::RendererOptions renderer_options;
  renderer_options.width = o.width;
  renderer_options.height = o.height;
  renderer_options.samples = o.samples;
  renderer_options.shadows = !o.no_shadows;
  render::Renderer renderer(renderer_options);
  const double fps = o.fps > 0 ? o.fps : render::default_frame_rate(*env);
  const auto sink = render::open_frame_sink(o.out, o.width, o.height, fps);
  const auto summaries = render::render_episodes(*env, *policy, renderer, episode_options, *sink);
  sink->finish();

  int successes = 0;
  for (const auto& s : summaries) successes += s.success ? 1 : 0;
  if (o.json) {
    nlohmann::ordered_json j;
    j["task"] = spec.id;
    j["backend"] = env_options.backend;
    j["policy"] = o.policy;
    j["seed"] = o.seed;
    j["out"] = o.out;
    j["width"] = o.width;
    j["height"] = o.height;
    j["fps"] = fps;
    j["frames"] = sink->frames();
    j["episodes"] = nlohmann::ordered_json::array();
    for (const auto& s : summaries) j["episodes"].push_back({{"return", s.ret}, {"length", s.length}, {"success", s.success}});
    out << j.dump(2) << '\n';
  } else {
    std::ostringstream seconds;
    seconds << std::fixed << std::setprecision(2) << sink->frames() / fps;
    out << "wrote " << sink->describe() << ": " << summaries.size() << " episode(s), " << sink->frames() << " frames, "
        << o.width << 'x' << o.height << " at " << fps << " fps (" << seconds.str() << " s); success " << successes
        << '/' << summaries.size() << '\n';
  }
  return 0;
}

}  // namespace goalbench::cli
