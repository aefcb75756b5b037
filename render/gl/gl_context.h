// gl_context: an OpenGL 4.5 core context with no window, through EGL.
//
// Uses Mesa's surfaceless platform (eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)),
// so it works with no X server and no GPU (llvmpipe); all drawing goes to framebuffer
// objects. The EXT entry points are used on purpose: through libepoxy the EGL 1.5 name
// eglGetPlatformDisplay aborts the process on Mesa.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace subdiv::render {

// Thrown when no OpenGL context can be made; what() is one line saying why.
class GlContextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class HeadlessContext {
 public:
  // Creates the context and makes it current on the calling thread. Throws GlContextError.
  HeadlessContext();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  void make_current();

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

// "renderer / version" of the current context (e.g. "llvmpipe (LLVM 15) / 4.5 (Core Profile) Mesa").
std::string gl_description();

// Prints the driver's debug messages (errors included) to stderr; on when SUBDIV_GL_DEBUG is set.
void enable_gl_debug_output();

// Throws std::runtime_error naming `where` when glGetError reports an error.
void check_gl(const char* where);

}  // namespace subdiv::render
