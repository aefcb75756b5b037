// `subdiv`: command-line front end of the workbench. Subcommands register themselves
// (see commands.h); this file only parses, dispatches and turns errors into one line.
#include "apps/cli/commands.h"
#include "apps/cli/vocabulary.h"
#include "mesh/mesh_io.h"
#include "mesh/resource.h"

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

void check_binary_applies(bool binary, const std::string& output) {
  const std::string ext = lower_extension(output);
  if (binary && ext != ".ply")
    throw CliError("--binary: only .ply has a binary form; " + output + " is " +
                   (ext.empty() ? "without extension" : ext) + " (drop --binary, or write .ply)");
}

void ensure_parent_dir(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  if (std::filesystem::is_directory(parent, ec)) return;
  throw CliError(path + ": the directory " + parent.string() +
                 (std::filesystem::exists(parent, ec) ? " is not a directory" : " does not exist (create it first)"));
}

}  // namespace subdiv::cli

namespace subdiv::cli {

CommandActions add_registered_commands(CLI::App& app) {
  app.require_subcommand(1);
#ifdef SUBDIV_VERSION
  app.set_version_flag("--version", std::string("subdiv ") + SUBDIV_VERSION);
#endif
  // Before or after the command's name (fallthrough).
  app.fallthrough();
  const CLI::Validator byte_size(
      [](std::string& s) {
        return subdiv::parse_byte_size(s) < 0 ? "expected a size from 1M to 1024T such as 512M or 2G, got '" + s + "'"
                                              : std::string();
      },
      "SIZE");
  app.add_option_function<std::string>(
         "--max-memory", [](const std::string& s) { subdiv::set_memory_budget(subdiv::parse_byte_size(s)); },
         "Memory a run may use, 1M..1024T, e.g. 2G (default: MemAvailable, lowered to a cgroup limit)")
      ->check(byte_size);
  auto& registry = command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandInfo& a, const CommandInfo& b) { return a.name < b.name; });
  CommandActions actions;
  for (auto& cmd : registry) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.description);
    actions.emplace_back(sub, cmd.setup(*sub));
  }
  return actions;
}

std::string command_list() {
  std::string names;
  for (const auto& cmd : command_registry()) names += (names.empty() ? "" : ", ") + cmd.name;
  return names;
}

// CLI11's own message, or for a missing or unknown command one that names it and lists the
// commands, or for an unknown option the nearest valid one (with the app: vocabulary.h).
std::string parse_error_message(const CLI::ParseError& e, int argc, char** argv, const CLI::App* app) {
  if (argc < 2) return "no command given; commands: " + command_list() + " (see subdiv --help)";
  const std::string first = argv[1];
  const auto& reg = command_registry();
  const bool known = std::any_of(reg.begin(), reg.end(), [&](const CommandInfo& c) { return c.name == first; });
  if (!known && !first.empty() && first[0] != '-')
    return "unknown command '" + first + "'; commands: " + command_list() + " (see subdiv --help)";
  if (app && dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const CLI::App* command = nullptr;
    for (int i = 1; i < argc && !command; ++i)
      for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; }))
        if (sub->get_name() == argv[i]) command = sub;
    const std::string hint = unknown_option_hint(*app, command, e.what());
    if (!hint.empty()) return hint;
  }
  return e.what();
}

}  // namespace subdiv::cli

int main(int argc, char** argv) {
  using namespace subdiv::cli;
  CLI::App app{"subdiv: Catmull-Clark subdivision and exact limit-surface workbench"};
  const CommandActions actions = add_registered_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "subdiv: " << parse_error_message(e, argc, argv, &app) << "\n";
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
