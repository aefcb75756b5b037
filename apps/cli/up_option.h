// up_option: `--up x|y|z|auto` of the commands that show a model (render, sheet, prt; the viewer
// adds the same flag with the same help, render::kUpAxisHelp): which way the model stands, applied to the control mesh
// before anything is built from it (render/core/model_frame.h has the automatic rule).
#pragma once

#include "apps/cli/commands.h"
#include "mesh/mesh.h"
#include "render/core/model_frame.h"

#include <string>

namespace subdiv::cli {

//! \brief Adds `--up` (default "auto") bound to `up`.
void add_up_option(CLI::App& sub, std::string& up);

//! \brief Parses `up`, finds the model's frame and rotates `mesh` into the display frame.
//! Prints "framing: up ..., front ... (why)" unless `quiet`.
//! \throw CliError naming --up for a bad value
render::ModelFrame orient_for_display(Mesh& mesh, const std::string& up, bool quiet);

}  // namespace subdiv::cli
