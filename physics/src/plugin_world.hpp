// Backends built as plugins, loaded at run time into their own symbol scope: the float build of
// Bullet cannot be linked into the process that holds the float64 one (same names, other layouts).
#pragma once

#include "goalbench/physics/world.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace goalbench::physics {

// The plugin file of a backend: $GOALBENCH_PLUGIN_DIR, else where this build put it.
std::filesystem::path plugin_path(const std::string& backend);

// Loads the backend's plugin (once) and compiles the scene with it. Throws std::invalid_argument
// naming the backend and the file if the plugin is missing or is not a goalbench backend.
std::unique_ptr<World> load_plugin_world(const Scene& scene, const std::string& backend);

}  // namespace goalbench::physics
