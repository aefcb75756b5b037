#include "apps/cli/render_options.h"

#include "mesh/mesh_io.h"

namespace subdiv::cli {

void add_render_io_options(CLI::App& sub, std::string& input, std::string& output, const std::string& output_help) {
  sub.add_option("input", input, "Input mesh (.obj, .off, .ply)")->required();
  sub.add_option("-o,--output", output, output_help)->required();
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
