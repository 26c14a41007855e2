// The MJCF our MuJoCo backend compiles a task's scene to (physics/mujoco/mjcf.hpp), written to a
// file: to read exactly what that backend loads, or to load it elsewhere. With
// bench/fetch_scene_as_reference.py it becomes a model the reference backend's logic runs
// (docs/results.md, "FetchPush's learning speed").
//
//   goalbench_scene_mjcf TASK OUT.xml
#include "../physics/mujoco/mjcf.hpp"
#include "goalbench/tasks/registry.hpp"

#include <cstdio>
#include <exception>
#include <fstream>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: goalbench_scene_mjcf TASK OUT.xml\n");
    return 2;
  }
  try {
    goalbench::tasks::EnvOptions options;
    options.backend = "mujoco";
    const auto env = goalbench::tasks::make_env(argv[1], options);
    std::ofstream out(argv[2]);
    out << goalbench::physics::scene_to_mjcf(env->world().scene());
    if (!out.flush()) {
      std::fprintf(stderr, "goalbench_scene_mjcf: cannot write %s\n", argv[2]);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "goalbench_scene_mjcf: %s\n", e.what());
    return 1;
  }
  return 0;
}
