#include "apps/cli/render_options.h"

#include "mesh/mesh_io.h"
#include "render/core/color_bar.h"
#include "render/core/color_scale.h"

namespace subdiv::cli {

void add_render_io_options(CLI::App& sub, std::string& input, std::string& output, const std::string& output_help) {
  sub.add_option("input", input, "Input mesh (.obj, .off, .ply)")->required();
  sub.add_option("-o,--output", output, output_help)->required();
}

void add_percentile_option(CLI::App& sub, double& percentile, CLI::Option* range) {
  auto* pct = sub.add_option("--percentile", percentile,
                             "Curvature colour range from the [P, 100-P] percentiles by surface area, 0 <= P < 50 "
                             "(default 1)");
  if (range) range->excludes(pct);
}

double checked_percentile(double p) {
  try {
    render::check_color_percentile(p);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--percentile: ") + e.what());
  }
  return p;
}

std::string percentile_range_words(double p, bool by_vertices) {
  return "percentiles " + render::color_bar_label(p) + " to " + render::color_bar_label(100 - p) + " by area" +
         (by_vertices ? " of the drawn vertices" : " over the limit surface");
}

void require_png_output(const std::string& output) {
  if (lower_extension(output) != ".png") throw CliError("-o: the output must be a .png file, got '" + output + "'");
}

RenderInputs load_render_inputs(const std::string& input, const std::string& env_path) {
  RenderInputs r{read_mesh(input), {}, nullptr};
  if (!env_path.empty()) r.env = render::load_env_map(env_path);
  try {
    r.context = std::make_unique<render::HeadlessContext>();
  } catch (const render::GlContextError& e) {
    throw CliError(e.what());
  }
  return r;
}

}  // namespace subdiv::cli
