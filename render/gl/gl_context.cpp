#include "render/gl/gl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstdlib>

namespace subdiv::render {

static std::string egl_error_string() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

HeadlessContext::HeadlessContext() {
  // Client extensions must name the surfaceless platform before we may ask for it.
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client_ext || std::string(client_ext).find("EGL_MESA_platform_surfaceless") == std::string::npos)
    throw GlContextError("no OpenGL context: EGL has no surfaceless platform (EGL_MESA_platform_surfaceless missing)");
  EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY)
    throw GlContextError("no OpenGL context: eglGetPlatformDisplayEXT failed " + egl_error_string());
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor))
    throw GlContextError("no OpenGL context: eglInitialize failed " + egl_error_string());
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(dpy);
    throw GlContextError("no OpenGL context: EGL cannot bind desktop OpenGL");
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n_configs = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &n_configs) || n_configs < 1) {
    eglTerminate(dpy);
    throw GlContextError("no OpenGL context: no EGL config for desktop OpenGL");
  }
  const EGLint ctx_attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
  if (ctx == EGL_NO_CONTEXT) {
    eglTerminate(dpy);
    throw GlContextError("no OpenGL context: cannot create an OpenGL 4.5 core context " + egl_error_string());
  }
  display_ = dpy;
  context_ = ctx;
  make_current();
  if (std::getenv("SUBDIV_GL_DEBUG")) enable_gl_debug_output();
}

HeadlessContext::~HeadlessContext() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

void HeadlessContext::make_current() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw GlContextError("no OpenGL context: eglMakeCurrent failed " + egl_error_string());
}

std::string gl_description() {
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " / " + str(GL_VERSION);
}

static void GLAPIENTRY print_gl_message(GLenum, GLenum type, GLuint, GLenum, GLsizei, const GLchar* msg, const void*) {
  std::fprintf(stderr, "GL%s: %s\n", type == GL_DEBUG_TYPE_ERROR ? " ERROR" : "", msg);
}

void enable_gl_debug_output() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(print_gl_message, nullptr);
}

void check_gl(const char* where) {
  GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04x", err);
    throw std::runtime_error(std::string("OpenGL error ") + buf + " in " + where);
  }
}

}  // namespace subdiv::render
