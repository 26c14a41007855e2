// Internal: the OpenGL headers (OSMesa exports the GL entry points itself) and the process's one
// off-screen context.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <mutex>
#include <string>

namespace goalbench::render::detail {

// The context is created on first use and lives until the process ends. OpenGL state is not
// thread-safe: hold the lock of make_current() while drawing.
class GlContext {
 public:
  static GlContext& instance();
  // Makes the context current on this thread and returns the lock that keeps others out.
  std::unique_lock<std::mutex> make_current();
  int max_samples() const { return max_samples_; }
  int max_size() const { return max_size_; }

 private:
  GlContext();
  OSMesaContext context_ = nullptr;
  unsigned char dummy_buffer_[4 * 4] = {};  // we draw into framebuffer objects, never into this
  std::mutex mutex_;
  int max_samples_ = 1;
  int max_size_ = 0;
};

// Throws std::runtime_error with `what` and the GL error if one is pending.
void check_gl(const char* what);

}  // namespace goalbench::render::detail
