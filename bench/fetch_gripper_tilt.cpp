// How far the Fetch gripper tilts from pointing down under random actions, on our backends and on
// the reference model (docs/tasks.md, Fetch): the weld holds the gripper's orientation, and each
// step's target is the gripper's quaternion plus (1, 0, 1, 0). Prints, per backend, the quaternion
// at the first reset (its sign is the backend's) and the tilt's mean and largest value over the
// same uniform random actions (20 episodes of FetchPush-v1).
//
//   goalbench_fetch_gripper_tilt        # the reference model from $GOALBENCH_REFERENCE_DIR or ../shared
#include "goalbench/reference/fetch_reference.hpp"
#include "goalbench/reference/reference_dir.hpp"
#include "goalbench/tasks/registry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <random>
#include <string>

namespace {

using namespace goalbench;
constexpr int kEpisodes = 20;

struct Tilt {
  double sum = 0, largest = 0;
  int count = 0;
  void add(const Eigen::Quaterniond& q) {
    const double a = q.angularDistance(tasks::fetch::kGripperDown.normalized());
    sum += a;
    largest = std::max(largest, a);
    ++count;
  }
};

void print(const std::string& backend, const Eigen::Quaterniond& first, const Tilt& tilt) {
  std::printf("%-10s first reset (w x y z) %+.4f %+.4f %+.4f %+.4f   tilt mean %.5f rad, largest %.4f\n",
              backend.c_str(), first.w(), first.x(), first.y(), first.z(), tilt.sum / tilt.count, tilt.largest);
}

}  // namespace

int main() {
  try {
    for (const std::string backend : {"bullet", "mujoco", "bullet-f32"}) {
      tasks::EnvOptions options;
      options.backend = backend;
      auto env = tasks::make_env("FetchPush-v1", options);
      const int gripper = env->world().scene().articulations[0].require_link("gripper_link");
      const auto orientation = [&] {
        return env->world().frame_pose(physics::FrameRef::of_link(0, gripper)).orientation;
      };
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> uniform(-1, 1);
      Tilt tilt;
      env->reset(100);
      const Eigen::Quaterniond first = orientation();
      for (int e = 0; e < kEpisodes; ++e) {
        env->reset(100 + e);
        for (int t = 0; t < env->spec().max_episode_steps; ++t) {
          tasks::Vector action(4);
          for (int k = 0; k < 4; ++k) action[k] = uniform(rng);
          env->step(action);
          tilt.add(orientation());
        }
      }
      print(backend, first, tilt);
    }
    const std::filesystem::path dir = reference::reference_dir();
    reference::FetchReference ref({"FetchPush-v1", dir});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uniform(-1, 1);
    Tilt tilt;
    const auto orientation = [&] {
      const Eigen::Vector4d q = ref.gripper_link_quaternion();
      return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    };
    ref.reset();
    const Eigen::Quaterniond first = orientation();
    for (int e = 0; e < kEpisodes; ++e) {
      ref.reset();
      for (int t = 0; t < 50; ++t) {
        Eigen::Vector4d action;
        for (int k = 0; k < 4; ++k) action[k] = uniform(rng);
        ref.step(action);
        tilt.add(orientation());
      }
    }
    print("reference", first, tilt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "goalbench_fetch_gripper_tilt: %s\n", e.what());
    return 1;
  }
  return 0;
}
