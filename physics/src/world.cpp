#include "goalbench/physics/world.hpp"

#include "bullet_world.hpp"
#include "mujoco_world.hpp"
#include "plugin_world.hpp"

#include <stdexcept>

namespace goalbench::physics {

std::vector<std::string> backend_names() {
#ifdef GOALBENCH_HAS_BULLET_F32
  return {"bullet", "mujoco", "bullet-f32"};
#else
  return {"bullet", "mujoco"};
#endif
}

std::unique_ptr<World> make_world(const Scene& scene, std::string_view backend) {
  scene.validate();
  if (backend == "bullet") return make_bullet_world(scene);
  if (backend == "mujoco") return make_mujoco_world(scene);
#ifdef GOALBENCH_HAS_BULLET_F32
  if (backend == "bullet-f32") return load_plugin_world(scene, "bullet-f32");
#endif
  std::string known;
  for (const auto& name : backend_names()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown physics backend '" + std::string(backend) + "' (known: " + known + ")");
}

}  // namespace goalbench::physics
