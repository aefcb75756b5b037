// gl_window: a GLFW window with an OpenGL 4.5 core context, the windowed front end of the
// renderer (the same Renderer draws into it as into headless contexts). GLFW 3.3 needs an
// X server; under CI use `xvfb-run -a`.
#pragma once

#include <string>

struct GLFWwindow;

namespace subdiv::render {

class GlWindow {
 public:
  // Throws GlContextError (gl_context.h) when GLFW or the context cannot start.
  GlWindow(int width, int height, const std::string& title);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  void request_close();
  void framebuffer_size(int& w, int& h) const;
  void swap_buffers();

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace subdiv::render
