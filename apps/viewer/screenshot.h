// screenshot: the viewer's screenshots. A screenshot is a full-MSAA render of the current state at
// a chosen size (default the window's), saved as PNG (the format follows the name's extension;
// other extensions are refused with one line), optionally with the ImGui panel composited over it
// at its on-screen size. Never overwrites by default: `p` saves the next free subdiv-view-NNN.png.
#pragma once

#include "render/core/image.h"
#include "render/gl/renderer.h"

#include <string>

struct ImDrawData;

namespace subdiv::viewer {

//! \brief Why `path` cannot name a screenshot ("" when it can): screenshots are PNG, so the name
//! must end in .png (any case).
std::string screenshot_name_problem(const std::string& path);
//! \brief 16..16384 pixels a side.
bool screenshot_size_ok(int width, int height);
//! \brief "WxH" into width and height; false (both untouched) when malformed or out of range.
bool parse_screenshot_size(const std::string& text, int& width, int& height);

//! \brief The renderer's last frame (width x height, as rendered) with `ui` drawn over it at its own
//! pixel size, top-left aligned (the panel as it is on screen). Needs the GL context current.
render::Image compose_with_ui(const render::Renderer& renderer, int width, int height, ImDrawData* ui);

}  // namespace subdiv::viewer
