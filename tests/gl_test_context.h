// The headless GL context the GL tests share. Where none can be made the tests skip with the
// reason, except in CI (CI=true), where llvmpipe is installed and a skip would hide a break.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "glpath/context.h"

namespace gltest {

struct SharedContext {
  std::unique_ptr<glpath::Context> context;
  std::string failure;
};

// Empty until a test first asks for the context.
inline std::optional<SharedContext>& context_slot() {
  static std::optional<SharedContext> slot;
  return slot;
}

inline SharedContext& shared_context() {
  auto& slot = context_slot();
  if (!slot) {
    slot.emplace();
    try {
      slot->context = glpath::Context::headless();
    } catch (const std::exception& e) {
      slot->failure = e.what();
    }
  }
  return *slot;
}

// Releases the context when the tests are done, before exit: the driver's worker threads are
// then gone by the time LeakSanitizer stops the world at exit (it crashed now and then when
// they were torn down by a static destructor instead).
class ReleaseContextAtTearDown : public ::testing::Environment {
 public:
  void TearDown() override { context_slot().reset(); }
};
inline ::testing::Environment* const kReleaseContext =
    ::testing::AddGlobalTestEnvironment(new ReleaseContextAtTearDown);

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
