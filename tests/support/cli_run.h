// Running the `subdiv` CLI (or any shell command) from tests: find the binary, run it
// through popen, capture stdout (and stderr when asked) and the exit status. The one runner of
// every CLI, viewer and render test (tests/support, linked by all of them).
#pragma once

#include "test_paths.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <fcntl.h>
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
inline CliRun run_shell(const std::string& cmd, Stderr err = Stderr::Discard, const std::filesystem::path& cwd = {}) {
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
inline CliRun run_subdiv(const std::string& args, Stderr err = Stderr::Discard, const std::filesystem::path& cwd = {}) {
  return run_shell("'" + subdiv_binary() + "' " + args, err, cwd);
}

// Start `subdiv ARGS...` (unquoted, one string each) in directory CWD without waiting, stdout
// and stderr to /dev/null; returns its pid (-1 on failure). Pair with wait_exit().
inline pid_t spawn_subdiv(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  const std::string bin = subdiv_binary(), dir = cwd.string();
  std::vector<char*> argv{const_cast<char*>(bin.c_str())};  // built before fork: no allocation after
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(127);
  const int null = ::open("/dev/null", O_WRONLY);
  ::dup2(null, 1), ::dup2(null, 2);
  ::execv(bin.c_str(), argv.data());
  ::_exit(127);
}

// Wait for PID; the raw waitpid status (WIFSIGNALED ...), -1 on failure.
inline int wait_exit(pid_t pid) {
  int status = 0;
  return ::waitpid(pid, &status, 0) == pid ? status : -1;
}

// A fresh empty directory for one test, under the system's temporary directory.
inline std::string temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("subdiv_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

// The unit cube as an OBJ control mesh in DIR, one corner pulled out so it is not symmetric.
inline std::string write_test_cube(const std::string& dir) {
  std::string path = dir + "/cube.obj";
  std::ofstream f(path);
  f << "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv -0.5 0.5 0.5\nv 0.5 0.5 0.5\n"
       "v -0.5 0.5 -0.5\nv 0.9 0.9 -0.9\nv -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\n"
       "f 1 2 4 3\nf 3 4 6 5\nf 5 6 8 7\nf 7 8 2 1\nf 2 8 6 4\nf 7 1 3 5\n";
  return path;
}

}  // namespace subdiv::test
