// dof gl-info, and dof apply and dof render with --path gl.
#include "gl_commands.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "args.h"
#include "commands.h"

#ifdef BOKEH_HAVE_GL
#include "engine_gl/renderer_gl.h"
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

std::string render_on_gl(const engine::Scene& scene, const engine::Camera& camera,
                         const engine::RenderSettings& settings, int frames, engine::Frame& frame) {
  const auto context = open_context(false);
  std::vector<double> gbuffer, light;
  try {
    engine_gl::GlRenderer renderer(scene);
    for (int i = 0; i < frames; ++i) {
      engine_gl::GlRenderTimes t;
      renderer.render(camera, settings, frame, &t);
      gbuffer.push_back(t.gbuffer_ms);
      light.push_back(t.light_ms);
    }
  } catch (const glpath::GlError& e) {
    throw RuntimeError(std::string("GL path: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  char line[160];
  std::snprintf(line, sizeof line, "G-buffer %.2f ms, light %.2f ms (GPU timer queries%s)",
                median(gbuffer), median(light), frames > 1 ? ", median" : "");
  return "GL path: " + glpath::gl_renderer() + ", " + glpath::gl_version() + ": " + line;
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

std::string render_on_gl(const engine::Scene&, const engine::Camera&, const engine::RenderSettings&,
                         int, engine::Frame&) {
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
