// curvature_shading: the per-vertex scalar field (e.g. mean curvature of the limit surface)
// through a colour map (colormap.h) over a chosen scale (color_scale.h: linear or log), lightly shaded by the key light
// so the shape stays readable. The colour map is a 1D texture made from color_map_table(), the same table the on-image
// colour bar uses. Shown with the linear tone map, a fully lit surface point has exactly the bar's colour.
#pragma once

#include "render/core/color_scale.h"
#include "render/core/colormap.h"
#include "render/gl/shading_module.h"

namespace subdiv::render {

class CurvatureShading : public ShadingModule {
 public:
  explicit CurvatureShading(ColorMap map = ColorMap::CoolWarm);
  ~CurvatureShading() override;
  CurvatureShading(const CurvatureShading&) = delete;
  CurvatureShading& operator=(const CurvatureShading&) = delete;

  std::string name() const override { return "curvature"; }
  std::string glsl() const override;
  void set_uniforms(ShaderProgram& p) const override;

  void set_map(ColorMap map);
  ColorMap map() const { return map_; }
  ColorScale scale;  // linear, log10 or symmetric log, as scale_to_unit maps it
  static constexpr int kTextureUnit = 6;

 private:
  ColorMap map_;
  unsigned texture_ = 0;
};

}  // namespace subdiv::render
