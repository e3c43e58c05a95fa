// A GL 4.5 core context, headless through EGL (no display, no X server: Mesa llvmpipe in CI,
// a GPU's own driver elsewhere) or in a GLFW window. The CPU path never needs one.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

struct GLFWwindow;

namespace glpath {

// No GL, or too old a GL: what() is one line saying which, for the user.
class GlUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A GL call failed or a shader did not build: a bug or a driver limit, not a missing GL.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Context {
 public:
  // EGL without a window: Mesa's surfaceless platform, else the first EGL device, else the
  // default display. Throws GlUnavailable with the reason when none gives GL 4.5 core.
  static std::unique_ptr<Context> headless();
  // A GLFW window (hidden unless visible) with a GL 4.5 core context, current on return.
  static std::unique_ptr<Context> window(int width, int height, const char* title, bool visible);

  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  void make_current();
  GLFWwindow* glfw_window() const { return window_; }        // null for headless
  const std::string& platform() const { return platform_; }  // "EGL surfaceless", "GLFW", ...

 private:
  Context() = default;
  void* egl_display_ = nullptr;
  void* egl_context_ = nullptr;
  GLFWwindow* window_ = nullptr;
  std::string platform_;
};

// Throws GlUnavailable unless the current context is GL 4.5 or newer, core profile.
void require_gl45();
// GL_RENDERER and GL_VERSION of the current context.
std::string gl_renderer();
std::string gl_version();

}  // namespace glpath
