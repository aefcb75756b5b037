// The `subdiv` CLI: each subcommand lives in its own cmd_<name>.cpp and registers itself
// with SUBDIV_REGISTER_COMMAND, so adding a command never touches main.cpp.
//
// A command's run function throws CliError (or MeshError) for bad input or options; main()
// prints the one-line message and exits 1. Output files are written atomically by the
// writers in mesh/ (temp file + rename), so a failed run leaves no partial file.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace subdiv::cli {

class CliError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// setup() adds the subcommand's options to `sub` and returns the action to run when the
// subcommand is chosen. The action returns the process exit status.
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandInfo {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<CommandInfo>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

#define SUBDIV_REGISTER_COMMAND(ident, name, description, setup) \
  static ::subdiv::cli::CommandRegistrar ident##_registrar(name, description, setup)

// Adds every registered command to APP (sorted by name, plus --version) and returns each
// subcommand with its action; main() and the option-parsing fuzzer (fuzz/fuzz_cli.cpp) share it.
using CommandActions = std::vector<std::pair<CLI::App*, std::function<int()>>>;
CommandActions add_registered_commands(CLI::App& app);
std::string parse_error_message(const CLI::ParseError& e, int argc, char** argv, const CLI::App* app = nullptr);

// Helpers shared by commands.
std::string lower_extension(const std::string& path);  // ".obj", ".ply", ... lower case
void ensure_parent_dir(const std::string& path);       // CliError unless the parent directory exists
// --binary with an output that has no binary form (.obj, .off): CliError naming both.
void check_binary_applies(bool binary, const std::string& output);

}  // namespace subdiv::cli
