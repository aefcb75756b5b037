#include "apps/cli/up_option.h"

#include <cstdio>
#include <stdexcept>

namespace subdiv::cli {

void add_up_option(CLI::App& sub, std::string& up) { sub.add_option("--up", up, render::kUpAxisHelp); }

render::ModelFrame orient_for_display(Mesh& mesh, const std::string& up, bool quiet) {
  render::UpAxis axis;
  try {
    axis = render::parse_up_axis(up);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--up: ") + e.what());
  }
  if (mesh.poly.n_vertices() == 0) return {};
  const render::ModelFrame frame = render::model_frame(mesh, axis);
  render::apply_model_frame(mesh, frame);
  if (!quiet) std::printf("framing: %s\n", frame.describe().c_str());
  return frame;
}

}  // namespace subdiv::cli
