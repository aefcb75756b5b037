// Running the `subdiv` CLI from tests: find the binary, run it through popen, capture
// stdout (and stderr when asked) and the exit status.
#pragma once

#include "test_paths.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace subdiv::test {

// The `subdiv` binary: SUBDIV_BIN_DIR, else ../bin from the test's working directory
// (build/tests under CTest). Empty when neither has it.
inline std::string subdiv_binary() {
  for (const std::string& dir : {bin_dir(), std::string("../bin")}) {
    std::filesystem::path p = std::filesystem::path(dir) / "subdiv";
    if (std::filesystem::exists(p)) return std::filesystem::absolute(p).string();
  }
  return {};
}

struct CliRun {
  int status = -1;  // exit status, -1 when the process did not exit normally
  std::string out;
};

enum class Stderr { Discard, Merge };

// Run `subdiv ARGS` (ARGS already quoted for the shell).
inline CliRun run_subdiv(const std::string& args, Stderr err = Stderr::Discard) {
  std::string cmd = "'" + subdiv_binary() + "' " + args + (err == Stderr::Merge ? " 2>&1" : " 2>/dev/null");
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int raw = ::pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace subdiv::test
