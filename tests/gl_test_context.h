// The headless GL context the GL tests share. Where none can be made the tests skip with the
// reason, except in CI (CI=true), where llvmpipe is installed and a skip would hide a break.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "glpath/context.h"

namespace gltest {

struct SharedContext {
  std::unique_ptr<glpath::Context> context;
  std::string failure;
};

// Made when a test first asks for it, and never destroyed: the driver's worker threads then
// sit idle at exit. Torn down at exit (or at tear-down), they were still going away when
// LeakSanitizer stopped the world, and its tracer crashed now and then (ctest, ASan build).
inline SharedContext& shared_context() {
  static SharedContext* const shared = [] {
    auto* s = new SharedContext;  // reachable from this static: not a leak
    try {
      s->context = glpath::Context::headless();
    } catch (const std::exception& e) {
      s->failure = e.what();
    }
    return s;
  }();
  return *shared;
}

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::strcmp(ci, "true") == 0;
}

}  // namespace gltest

// In a test body: makes the shared context current, or skips (fails in CI) with the reason.
#define REQUIRE_GL_CONTEXT()                                                      \
  do {                                                                            \
    auto& shared = ::gltest::shared_context();                                    \
    if (!shared.context) {                                                        \
      if (::gltest::in_ci()) FAIL() << "no GL context in CI: " << shared.failure; \
      GTEST_SKIP() << "no GL context: " << shared.failure;                        \
    }                                                                             \
    shared.context->make_current();                                               \
  } while (0)
