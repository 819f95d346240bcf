// An OpenGL 4.5 core context without a display: OSMesa's software rasteriser (llvmpipe). Every draw goes
// to framebuffer objects of our own; OSMesa's buffer is only a placeholder it needs to make the context
// current (platform.md: no loader, never libGL).
#pragma once

#include <string>
#include <vector>

namespace tubeswarm {

class OffscreenContext {
 public:
  // Creates the context and makes it current on this thread; throws std::runtime_error if OSMesa cannot.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  std::string renderer() const;  // "llvmpipe (LLVM ...)", "4.5 (Core Profile) Mesa ..."
  int max_samples() const;       // largest MSAA sample count of a renderbuffer

 private:
  void* context_ = nullptr;            // OSMesaContext
  std::vector<unsigned char> buffer_;  // OSMesa's placeholder colour buffer
};

// Throws std::runtime_error naming `what` if OpenGL has recorded an error.
void check_gl(const char* what);

}  // namespace tubeswarm
