# The tests decode the renderer's MP4 files back with libavformat on their own.
pkg_check_modules(RENDER_TEST_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
goalbench_test(render_tests
  SOURCES render_tests.cpp video_tests.cpp
  LIBS goalbench_render_episodes goalbench_tasks PkgConfig::RENDER_TEST_FFMPEG)
