// Built only without the renderer (SUBDIV_BUILD_RENDER=OFF): `render` and `sheet` still exist
// as commands, so that asking for them says why they cannot run instead of "unknown command".
#include "apps/cli/commands.h"

#include <iostream>

namespace subdiv::cli {
namespace {

CommandSetup unavailable(const std::string& name) {
  return [name](CLI::App& sub) -> std::function<int()> {
    // Whatever was given (mesh, options): the answer is the same. prefix_command keeps every
    // argument after the command with it, so that none reaches the main parser as unexpected.
    sub.fallthrough(false);  // (main() lets commands pass what they do not know up; not here)
    sub.prefix_command();
    sub.allow_extras();
    return [name] {
      std::cerr << "subdiv " << name
                << ": this build has no renderer (configured with SUBDIV_BUILD_RENDER=OFF: no OpenGL stack); "
                   "rebuild with -DSUBDIV_BUILD_RENDER=ON\n";
      return 1;
    };
  };
}

}  // namespace

SUBDIV_REGISTER_COMMAND(render, "render", "Render a mesh to PNG (not in this build: no renderer)",
                        unavailable("render"));
SUBDIV_REGISTER_COMMAND(sheet, "sheet", "A contact sheet of renders (not in this build: no renderer)",
                        unavailable("sheet"));

}  // namespace subdiv::cli
