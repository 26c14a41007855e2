#include "plugin_world.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

namespace goalbench::physics {

std::filesystem::path plugin_path(const std::string& backend) {
  const char* dir = std::getenv("GOALBENCH_PLUGIN_DIR");
  const std::filesystem::path base = dir ? std::filesystem::path(dir) : std::filesystem::path(GOALBENCH_PLUGIN_DIR);
  std::string file = "libgoalbench_" + backend + ".so";
  for (char& c : file)
    if (c == '-') c = '_';
  return base / file;
}

std::unique_ptr<World> load_plugin_world(const Scene& scene, const std::string& backend) {
  using Factory = World* (*)(const Scene*);
  static std::mutex mutex;
  static std::map<std::string, Factory> loaded;  // plugins stay loaded: their worlds' code lives there
  Factory factory = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = loaded.find(backend);
    if (it == loaded.end()) {
      const std::filesystem::path path = plugin_path(backend);
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
      if (!handle)
        throw std::invalid_argument("backend '" + backend + "': cannot load its plugin " + path.string() + ": " +
                                    dlerror());
      auto* symbol = reinterpret_cast<Factory>(dlsym(handle, "goalbench_make_world"));
      if (!symbol)
        throw std::invalid_argument("backend '" + backend + "': " + path.string() + " is not a goalbench backend");
      it = loaded.emplace(backend, symbol).first;
    }
    factory = it->second;
  }
  return std::unique_ptr<World>(factory(&scene));
}

}  // namespace goalbench::physics
