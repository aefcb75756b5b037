// Shared by the render tests: one headless EGL context per test executable; tests skip
// with a clear message (not fail) when no context can be made on this machine.
#pragma once

#include "render/gl/gl_context.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace subdiv::test {

inline render::HeadlessContext* gl_context(std::string* why = nullptr) {
  static std::unique_ptr<render::HeadlessContext> ctx;
  static std::string error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      ctx = std::make_unique<render::HeadlessContext>();
    } catch (const render::GlContextError& e) {
      error = e.what();
    }
  }
  if (why) *why = error;
  return ctx.get();
}

}  // namespace subdiv::test

#define SUBDIV_REQUIRE_GL()                                                           \
  do {                                                                                \
    std::string why_;                                                                 \
    if (!subdiv::test::gl_context(&why_)) GTEST_SKIP() << "no EGL context: " << why_; \
  } while (0)
