// Running the `subdiv` CLI (or any shell command) from tests: find the binary, run it
// through popen, capture stdout (and stderr when asked) and the exit status.
#pragma once

#include "test_paths.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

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
  std::string err;  // stderr, filled only with Stderr::Capture
};

// Where the command's stderr goes: dropped, appended to out (2>&1), or into err on its own
// (through a temporary file outside the test's directories, removed afterwards).
enum class Stderr { Discard, Merge, Capture };

// Run the shell command CMD, in directory CWD when one is given.
inline CliRun run_shell(const std::string& cmd, Stderr err = Stderr::Discard,
                        const std::filesystem::path& cwd = {}) {
  CliRun r;
  std::string err_file;
  if (err == Stderr::Capture) {
    err_file = (std::filesystem::temp_directory_path() / "subdiv_cli_stderr_XXXXXX").string();
    const int fd = ::mkstemp(err_file.data());
    if (fd < 0) return r;
    ::close(fd);
  }
  const std::string redirect = err == Stderr::Merge     ? " 2>&1"
                               : err == Stderr::Capture ? " 2>'" + err_file + "'"
                                                        : " 2>/dev/null";
  const std::string full = (cwd.empty() ? "" : "cd '" + cwd.string() + "' && ") + cmd + redirect;
  if (FILE* p = ::popen(full.c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int raw = ::pclose(p);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  if (!err_file.empty()) {
    std::ifstream e(err_file);
    r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
    e.close();
    std::remove(err_file.c_str());
  }
  return r;
}

// Run `subdiv ARGS` (ARGS already quoted for the shell), in directory CWD when one is given.
inline CliRun run_subdiv(const std::string& args, Stderr err = Stderr::Discard,
                         const std::filesystem::path& cwd = {}) {
  return run_shell("'" + subdiv_binary() + "' " + args, err, cwd);
}

}  // namespace subdiv::test
