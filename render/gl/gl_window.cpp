#include "render/gl/gl_window.h"

#include "render/gl/gl_context.h"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <cstdlib>

namespace subdiv::render {

static std::string g_glfw_error;
static void record_glfw_error(int, const char* msg) { g_glfw_error = msg ? msg : "?"; }

GlWindow::GlWindow(int width, int height, const std::string& title) {
  glfwSetErrorCallback(record_glfw_error);
  if (!glfwInit())
    throw GlContextError("no window: GLFW cannot start (" + g_glfw_error + "); is there an X server? try xvfb-run -a");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw GlContextError("no window: cannot create an OpenGL 4.5 core window (" + g_glfw_error + ")");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);
  if (std::getenv("SUBDIV_GL_DEBUG")) enable_gl_debug_output();
}

GlWindow::~GlWindow() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool GlWindow::should_close() const { return glfwWindowShouldClose(window_); }
void GlWindow::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void GlWindow::framebuffer_size(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }
void GlWindow::swap_buffers() { glfwSwapBuffers(window_); }

}  // namespace subdiv::render
