// color_bar: the legend of a colour-mapped field, drawn on the image: a vertical bar of the
// colour map with tick values (min, mid, max) and the field's name.
#pragma once

#include "render/colormap.h"
#include "render/overlay.h"

#include <string>

namespace subdiv::render {

// Places the bar at the right edge of a width x height image, sized to the image.
void draw_color_bar(Overlay& overlay, int width, int height, ColorMap map, const FieldRange& range,
                    const std::string& label);

// Tick label text: 3 significant digits, e.g. "-1.25", "0.0312", "1.2e+03".
std::string format_tick(float value);

}  // namespace subdiv::render
