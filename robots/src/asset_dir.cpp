#include "goalbench/robots/urdf.hpp"

#include <cstdlib>

namespace goalbench::robots {

std::filesystem::path asset_dir() {
  // The environment wins so an installed or relocated build can point at its assets.
  if (const char* dir = std::getenv("GOALBENCH_ASSETS"); dir != nullptr && *dir != '\0') return dir;
  return GOALBENCH_ASSET_DIR;
}

}  // namespace goalbench::robots
