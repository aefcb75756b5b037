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

namespace subdiv::test {
// True in the sanitizer build (AddressSanitizer, g++ or clang). Suites that repeat one check
// over dozens of shapes or files run a subset there (sanitizer_subset), so that CI's ASan pass
// fits its time budget: every code path still runs instrumented, on fewer inputs. The normal
// build runs every input.
constexpr bool sanitized_build() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}
// Every `keep_every`-th element of v (starting with the first) in the sanitizer build; all of v
// otherwise.
template <class T>
T sanitizer_subset(T v, size_t keep_every = 4) {
  if (!sanitized_build() || keep_every <= 1) return v;
  T out;
  size_t i = 0;
  for (auto& x : v)
    if (i++ % keep_every == 0) out.push_back(std::move(x));
  return out;
}
}  // namespace subdiv::test

// Leaves a test out of the sanitizer build with the reason (a long numeric sweep or solve whose
// code paths other tests run instrumented); it runs in the normal build. docs/ROBUSTNESS.md
// lists these tests.
#define SUBDIV_SKIP_UNDER_SANITIZERS(why)                                                            \
  do {                                                                                               \
    if (subdiv::test::sanitized_build()) GTEST_SKIP() << "left out of the sanitizer build: " << why; \
  } while (0)
