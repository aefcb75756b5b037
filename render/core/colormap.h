// colormap: the colour maps of scalar fields (curvature), the one colour vocabulary of the
// `curvature` PLY colours and legend, the renderer's curvature shading (a 1D texture of
// color_map_table) and its on-image colour bar, the contact sheet and the viewer:
//   CoolWarm  Moreland 2009, "Diverging Color Maps for Scientific Visualization" (signed
//             fields, centred on zero)
//   Viridis   van der Walt & Smith, matplotlib 2015 (perceptually uniform, sequential)
//   Magma     the same authors' sequential map with a dark end
// All are the published 256-entry tables (colormap_tables.cpp), interpolated linearly.
// Colours are display (sRGB-encoded) values in [0, 1].
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace subdiv::render {

enum class ColorMap { CoolWarm, Viridis, Magma };

//! \brief "coolwarm" (also "diverging") | "viridis" | "magma", any case.
//! \throw std::invalid_argument naming the map and the choices
ColorMap parse_color_map(const std::string& name);
//! \brief The name parse_color_map accepts.
std::string color_map_name(ColorMap map);
//! \brief True for CoolWarm, the map for signed fields.
bool color_map_diverging(ColorMap map);

//! \brief Colour at t in [0, 1] (clamped; NaN gives the middle), linear between table entries.
std::array<float, 3> color_map_color(ColorMap map, double t);
//! \brief The same as 8-bit sRGB; NaN t (an undefined value) gives the neutral grey kNeutral8.
std::array<std::uint8_t, 3> color_map_color8(ColorMap map, double t);
inline constexpr std::array<std::uint8_t, 3> kNeutral8{128, 128, 128};

//! \brief n >= 2 samples at t = i / (n - 1) (the renderer's 1D texture).
std::vector<glm::vec3> color_map_table(ColorMap map, int n);

}  // namespace subdiv::render
