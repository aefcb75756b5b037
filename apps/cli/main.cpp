// `subdiv`: command-line front end of the workbench. Subcommands register themselves
// (see commands.h); this file only parses, dispatches and turns errors into one line.
#include "apps/cli/commands.h"
#include "mesh/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>

namespace subdiv::cli {

std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> registry;
  return registry;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void ensure_parent_dir(const std::string& path) {
  auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw CliError(path + ": cannot create directory " + parent.string() + ": " + ec.message());
  }
}

}  // namespace subdiv::cli

int main(int argc, char** argv) {
  using namespace subdiv::cli;
  CLI::App app{"subdiv: Catmull-Clark subdivision and exact limit-surface workbench"};
  app.require_subcommand(1);
  auto& registry = command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandInfo& a, const CommandInfo& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& cmd : registry) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.description);
    actions.emplace_back(sub, cmd.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "subdiv: " << e.what() << "\n";
    return e.get_exit_code() == 0 ? 0 : 1;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const subdiv::MeshError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const CliError& e) {
    std::cerr << "subdiv: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "subdiv: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "subdiv: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
