#include "test_paths.h"

#include <cstdlib>
#include <filesystem>

namespace subdiv::test {
static std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}
std::string source_dir() { return env_or("SUBDIV_SOURCE_DIR", SUBDIV_DEFAULT_SOURCE_DIR); }
std::string shared_dir() {
  std::string d = env_or("SUBDIV_SHARED_DIR", SUBDIV_DEFAULT_SHARED_DIR);
  return std::filesystem::is_directory(d + "/models") ? d : std::string();
}
std::string bin_dir() { return env_or("SUBDIV_BIN_DIR", SUBDIV_DEFAULT_BIN_DIR); }
std::string model(const std::string& name) { return source_dir() + "/models/" + name; }
}  // namespace subdiv::test
