// dof gl-info and dof apply --path gl.
#include "gl_commands.h"

#include <cstdio>

#include "args.h"
#include "commands.h"

#ifdef BOKEH_HAVE_GL
#include "glpath/context.h"
#include "postfx_gl/dof_gl.h"
#endif

namespace dofcli {

#ifdef BOKEH_HAVE_GL
namespace {

std::unique_ptr<glpath::Context> open_context(bool window) {
  try {
    return window ? glpath::Context::window(64, 64, "dof gl-info", false)
                  : glpath::Context::headless();
  } catch (const glpath::GlUnavailable& e) {
    throw RuntimeError(e.what());
  }
}

}  // namespace

std::string apply_on_gl(const postfx::DofSettings& settings, const postfx::ConstRgbView& color,
                        postfx::ConstImageView depth, const postfx::RgbView& out,
                        postfx::PassTimes* gpu_times) {
  const auto context = open_context(false);
  try {
    postfx_gl::GlDepthOfField dof(settings);
    dof.apply(color, depth, out, gpu_times);
  } catch (const glpath::GlError& e) {
    throw RuntimeError(std::string("GL path: ") + e.what());
  }
  return glpath::gl_renderer() + ", " + glpath::gl_version();
}
#else
namespace {
const char* const kNoGl =
    "this dof was built without the GL path (BOKEH_GL=OFF, or libepoxy-dev, libglfw3-dev or "
    "glslang-tools missing at configure time)";
}

std::string apply_on_gl(const postfx::DofSettings&, const postfx::ConstRgbView&,
                        postfx::ConstImageView, const postfx::RgbView&, postfx::PassTimes*) {
  throw RuntimeError(kNoGl);
}
#endif

int run_gl_info(std::span<const std::string> argv) {
  Args args({{"window", "", "off",
              "open a hidden GLFW window (needs a display) instead of headless EGL", "Context"}});
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof gl-info [--window]",
                         "Creates the GL path's GL 4.5 core context and prints its platform, "
                         "GL_RENDERER and GL_VERSION.\nExit status: 0 a context was made, 1 no "
                         "GL or too old a GL (one line saying which), 2 usage error.")
                   .c_str(),
               stdout);
    return 0;
  }
#ifdef BOKEH_HAVE_GL
  const auto context = open_context(args.has("window"));
  std::printf("platform    %s\nGL_RENDERER %s\nGL_VERSION  %s\n", context->platform().c_str(),
              glpath::gl_renderer().c_str(), glpath::gl_version().c_str());
  return 0;
#else
  throw RuntimeError(kNoGl);
#endif
}

}  // namespace dofcli
