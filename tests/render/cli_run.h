// Shared by the render CLI / viewer / golden tests: run a command line, write a test cube.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace subdiv::test {

struct RunResult {
  int status = -1;     // exit code (-1: did not exit normally)
  std::string output;  // stdout + stderr
};

inline RunResult run_command(const std::string& cmd) {
  RunResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// A fresh empty directory for one test.
inline std::string temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("subdiv_render_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

// The unit cube as an OBJ control mesh, with one corner pulled out so it is not symmetric.
inline std::string write_test_cube(const std::string& dir) {
  std::string path = dir + "/cube.obj";
  std::ofstream f(path);
  f << "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv -0.5 0.5 0.5\nv 0.5 0.5 0.5\n"
       "v -0.5 0.5 -0.5\nv 0.9 0.9 -0.9\nv -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\n"
       "f 1 2 4 3\nf 3 4 6 5\nf 5 6 8 7\nf 7 8 2 1\nf 2 8 6 4\nf 7 1 3 5\n";
  return path;
}

}  // namespace subdiv::test
