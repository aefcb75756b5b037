// What every fuzz target checks besides "no crash, no leak, no hang, no huge allocation"
// (those are libFuzzer's and the sanitizers'): a refused input gives one line that starts
// with the name the reader was given.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace subdiv::fuzz {

[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "fuzz check failed: %s\n", why.c_str());
  std::abort();
}

inline void check(bool ok, const std::string& why) {
  if (!ok) fail(why);
}

// MESSAGE is one line starting with NAME followed by ':'.
inline void check_message(const std::string& message, const std::string& name) {
  check(message.rfind(name + ":", 0) == 0, "message does not start with '" + name + ":': " + message);
  check(message.find('\n') == std::string::npos, "message has more than one line: " + message);
}

}  // namespace subdiv::fuzz
