// Paths for tests: the source tree, ../shared (may be absent in a user's clone) and bin/.
#pragma once
#include <string>

namespace subdiv::test {
std::string source_dir();                    // SUBDIV_SOURCE_DIR
std::string shared_dir();                    // SUBDIV_SHARED_DIR, "" if it does not exist
std::string bin_dir();                       // SUBDIV_BIN_DIR (where the `subdiv` CLI is)
std::string model(const std::string& name);  // source_dir()/models/name
}  // namespace subdiv::test

// Skip the current test with a clear message when ../shared is absent.
#define SUBDIV_REQUIRE_SHARED()                                                     \
  do {                                                                              \
    if (subdiv::test::shared_dir().empty())                                         \
      GTEST_SKIP() << "../shared is absent: shared models and env maps not tested"; \
  } while (0)
