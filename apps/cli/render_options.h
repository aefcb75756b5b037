// What the rendering commands (`render`, `sheet`) share: their input/output options and the
// setup before the first frame (the output check, the mesh, the environment map and a
// headless OpenGL context).
#pragma once

#include "apps/cli/commands.h"
#include "mesh/mesh.h"
#include "render/core/env_map.h"
#include "render/gl/gl_context.h"

#include <memory>
#include <string>

namespace subdiv::cli {

// The positional input mesh and the required -o,--output image (OUTPUT_HELP describes it).
void add_render_io_options(CLI::App& sub, std::string& input, std::string& output, const std::string& output_help);

// CliError unless OUTPUT is a .png file.
void require_png_output(const std::string& output);

// --percentile P of the automatic curvature colour range ([P, 100 - P] by area over the limit
// surface, render/core/field_distribution.h), as `curvature` has it; excludes `range`.
void add_percentile_option(CLI::App& sub, double& percentile, CLI::Option* range);
// P when 0 <= P < 50, else a CliError naming --percentile.
double checked_percentile(double p);
// How the printed range was chosen: "percentiles 1 to 99 by area over the limit surface" (or
// "... of the drawn vertices" when `by_vertices`).
std::string percentile_range_words(double p, bool by_vertices);

struct RenderInputs {
  Mesh mesh;
  render::EnvMap env;                                // empty without --env
  std::unique_ptr<render::HeadlessContext> context;  // current on this thread
};

// Reads INPUT, loads the environment map ENV_PATH unless it is empty, then creates the
// headless context (in that order); a context that cannot be made is a CliError.
RenderInputs load_render_inputs(const std::string& input, const std::string& env_path);

}  // namespace subdiv::cli
