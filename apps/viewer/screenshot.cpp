// epoxy before anything that includes GL/gl.h (GLFW).
#include <epoxy/gl.h>

#include "apps/viewer/screenshot.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

namespace subdiv::viewer {

std::string screenshot_name_problem(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".png") return "screenshots are PNG; '" + path + "' does not end in .png";
  if (std::filesystem::path(path).stem().empty()) return "'" + path + "' has no file name";
  return {};
}

bool screenshot_size_ok(int width, int height) {
  return width >= 16 && height >= 16 && width <= 16384 && height <= 16384;
}

bool parse_screenshot_size(const std::string& text, int& width, int& height) {
  int w = 0, h = 0;
  char x = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &tail) != 3 || (x != 'x' && x != 'X')) return false;
  if (!screenshot_size_ok(w, h)) return false;
  width = w, height = h;
  return true;
}

render::Image compose_with_ui(const render::Renderer& renderer, int width, int height, ImDrawData* ui) {
  GLuint fbo = 0, color = 0;
  glCreateFramebuffers(1, &fbo);
  glCreateRenderbuffers(1, &color);
  glNamedRenderbufferStorage(color, GL_RGBA8, width, height);
  glNamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  renderer.blit_to(fbo, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, width, height);
  if (ui) {
    // The same draw lists over a frame of this size: the backend's viewport and projection follow
    // DisplaySize, so the panel keeps its pixel size and its place at the top left.
    ImDrawData frame = *ui;
    frame.DisplaySize = ImVec2(float(width) / std::max(ui->FramebufferScale.x, 1e-3f),
                               float(height) / std::max(ui->FramebufferScale.y, 1e-3f));
    ImGui_ImplOpenGL3_RenderDrawData(&frame);
  }
  render::Image img(width, height);
  std::vector<std::uint8_t> rows(size_t(width) * size_t(height) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < height; ++y)  // GL's row 0 is the bottom
    std::copy_n(&rows[size_t(height - 1 - y) * size_t(width) * 4], size_t(width) * 4, img.at(0, y));
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // the panel's blending leaves alpha < 1
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &color);
  return img;
}

}  // namespace subdiv::viewer
