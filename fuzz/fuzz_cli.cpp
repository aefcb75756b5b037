// libFuzzer target: the `subdiv` command line's option parsing (every registered command,
// exactly as main() builds it, apps/cli/main.cpp). The input is split at NUL or newline bytes
// into argv. Parsing must either succeed or throw CLI11's ParseError; nothing is run, so no
// file is read or written.
#include "apps/cli/commands.h"
#include "fuzz/fuzz_check.h"

#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace subdiv::cli;
  static CLI::App* app = [] {
    auto* a = new CLI::App("subdiv");
    static const CommandActions actions = add_registered_commands(*a);
    return a;
  }();
  std::vector<std::string> args{"subdiv"};
  std::string cur;
  for (size_t i = 0; i < size && args.size() < 64; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      args.push_back(cur), cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) args.push_back(cur);
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  app->clear();
  try {
    app->parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    const std::string msg = parse_error_message(e, static_cast<int>(argv.size()), argv.data());
    subdiv::fuzz::check(!msg.empty() || e.get_exit_code() == 0, "empty parse error message");
  }
  return 0;
}
