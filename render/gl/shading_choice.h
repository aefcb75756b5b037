// shading_choice: the names the CLI and the viewer use for shading and shadow modes.
//   shading: phong | curvature[:FIELD] (FIELD: curvature_field.h) | env | mirror | prt
//   shadows: none | hard | pcf | pcss
#pragma once

#include "render/core/limit_tessellation.h"
#include "render/gl/renderer.h"

#include <string>

namespace subdiv::render {

struct ShadingChoice {
  Shading shading = Shading::Phong;
  CurvatureField field = CurvatureField::Mean;  // for Shading::Curvature
};

// Throw std::invalid_argument with a one-line message naming the accepted values.
ShadingChoice parse_shading(const std::string& text);
ShadowMode parse_shadow_mode(const std::string& text);
std::string shadow_mode_name(ShadowMode m);

}  // namespace subdiv::render
