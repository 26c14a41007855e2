// The MuJoCo backend's compiler: a Scene as MJCF text, which mj_loadXML reads from memory.
// Public so that tests and users can read (and load elsewhere) exactly what the backend loads.
#pragma once

#include "goalbench/physics/scene.hpp"

#include <string>
#include <vector>

namespace goalbench::physics {

// MJCF for the scene: one MuJoCo body per link (named "a{k}/{link}") and per Body ("b{i}/{body}"),
// hinge / slide joints named like their child link's body, <general> actuators "servo{i}", mocap
// bodies "weld{i}/target" with <weld> equalities "weld{i}". Throws std::invalid_argument
// ("mujoco: ...", naming the element) for what MuJoCo cannot express (restitution, a free body with
// different linear and angular damping, a moving link without mass).
std::string scene_to_mjcf(const Scene& scene);

namespace mujoco_detail {

// The MJCF and the MuJoCo names of the description's elements, for looking them up after loading.
struct CompiledMjcf {
  std::string xml;
  std::vector<std::vector<std::string>> link_bodies;  // [articulation][link] -> body name
  std::vector<std::vector<std::string>> link_joints;  // [articulation][link] -> joint name ("" if none)
  std::vector<std::string> bodies;                    // [body] -> body name
  std::vector<std::string> body_joints;               // [body] -> free joint name ("" if static)
  std::vector<std::string> root_joints;               // [articulation] -> free joint name ("" if fixed base)
  std::vector<std::string> servos;                    // actuator names
  std::vector<std::string> weld_targets;              // mocap body names
  std::vector<std::pair<std::string, FrameRef>> geoms;  // every geom's name and owner
};

CompiledMjcf compile_mjcf(const Scene& scene);

}  // namespace mujoco_detail
}  // namespace goalbench::physics
