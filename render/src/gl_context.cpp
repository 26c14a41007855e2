#include "gl.hpp"

#include <algorithm>
#include <stdexcept>

namespace goalbench::render::detail {

GlContext& GlContext::instance() {
  static GlContext context;
  return context;
}

GlContext::GlContext() {
  // Asking for 3.3 core gives the highest core profile llvmpipe has (4.5). No default depth or
  // stencil buffer: every pass draws into our own framebuffer objects.
  const int attributes[] = {OSMESA_FORMAT,        OSMESA_RGBA,  OSMESA_DEPTH_BITS,
                            0,                    OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS,    0,            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,  OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3+ core context (libOSMesa, llvmpipe)");
  if (!OSMesaMakeCurrent(context_, dummy_buffer_, GL_UNSIGNED_BYTE, 1, 1))
    throw std::runtime_error("OSMesa: cannot make the OpenGL context current");
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples_);
  GLint renderbuffer = 0, viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  max_size_ = std::min({renderbuffer, viewport[0], viewport[1]});
  max_samples_ = std::max(max_samples_, 1);
}

std::unique_lock<std::mutex> GlContext::make_current() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (OSMesaGetCurrentContext() != context_ &&
      !OSMesaMakeCurrent(context_, dummy_buffer_, GL_UNSIGNED_BYTE, 1, 1))
    throw std::runtime_error("OSMesa: cannot make the OpenGL context current");
  return lock;
}

void check_gl(const char* what) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error 0x") + [&] {
      static const char* hex = "0123456789abcdef";
      std::string s;
      for (int shift = 12; shift >= 0; shift -= 4) s += hex[(error >> shift) & 0xf];
      return s;
    }() + " in " + what);
}

}  // namespace goalbench::render::detail
