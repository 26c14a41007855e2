# render: off-screen OpenGL (OSMesa, llvmpipe; no display, no GPU) drawing of a scene description
# at the poses a physics world reports; cameras; PNG frames; H.264 MP4 through FFmpeg's libraries;
# episodes of a task rendered to video.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_path(STB_EASY_FONT_DIR stb_easy_font.h PATH_SUFFIXES stb REQUIRED)

add_library(goalbench_render
  src/gl_context.cpp
  src/geometry.cpp
  src/camera.cpp
  src/renderer.cpp
  src/image.cpp
  src/video.cpp
  src/overlay.cpp)
target_include_directories(goalbench_render PUBLIC include)
target_include_directories(goalbench_render SYSTEM PRIVATE ${STB_EASY_FONT_DIR})
# The renderer draws a scene description at a world's poses: it knows physics, not tasks.
target_link_libraries(goalbench_render
  PUBLIC goalbench_physics
  PRIVATE goalbench_io PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG Threads::Threads)

# Episodes of a task drawn frame by frame (episode.hpp takes a tasks::Env and a tasks::Policy):
# the one place where rendering meets tasks.
add_library(goalbench_render_episodes src/episode.cpp)
target_link_libraries(goalbench_render_episodes PUBLIC goalbench_render goalbench_tasks PRIVATE goalbench_io)

