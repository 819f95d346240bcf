#include "render/gl_context.hpp"

#include <stdexcept>

#include "render/gl.hpp"

#include <GL/osmesa.h>

namespace tubeswarm {

namespace {
constexpr int kPlaceholderSize = 16;  // [px] OSMesa's own buffer, never drawn to
}

OffscreenContext::OffscreenContext() {
  const int attributes[] = {OSMESA_FORMAT,     OSMESA_RGBA, OSMESA_DEPTH_BITS,         0,
                            OSMESA_PROFILE,    OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 4,
                            OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr)
    throw std::runtime_error("OSMesa could not create an OpenGL 4.5 core context (is libosmesa6 installed?)");
  buffer_.assign(4 * kPlaceholderSize * kPlaceholderSize, 0);
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, kPlaceholderSize,
                         kPlaceholderSize)) {
    OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
    throw std::runtime_error("OSMesa could not make its OpenGL context current");
  }
}

OffscreenContext::~OffscreenContext() { OSMesaDestroyContext(static_cast<OSMesaContext>(context_)); }

std::string OffscreenContext::renderer() const {
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(name ? name : "?") + ", OpenGL " + (version ? version : "?");
}

int OffscreenContext::max_samples() const {
  GLint samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  return samples;
}

void check_gl(const char* what) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error ") + std::to_string(error) + " in " + what);
}

}  // namespace tubeswarm
