// Depth of field on one EXR through the installed package (bokeh::postfx): linear RGB and a
// depth channel Z (metres along the view axis, +inf for sky) in, postfx's default method with
// a thin lens, linear RGB out. docs/integration.md quotes it.
//   postfx_exr IN.exr OUT.exr [FOCUS_M [F_NUMBER]]      (a 50 mm lens on a 36 mm sensor)
#include <cstdio>
#include <exception>
#include <string>

#include "exr.h"
#include "postfx/dof.h"

int main(int argc, char** argv) try {
  if (argc < 3 || argc > 5) {
    std::fputs("usage: postfx_exr IN.exr OUT.exr [FOCUS_M [F_NUMBER]]\n", stderr);
    return 2;
  }
  auto in = OIIO::ImageInput::open(argv[1]);
  if (!in) throw std::runtime_error(OIIO::geterror());
  postfx::RgbImage color;
  color.c = {read_channel(*in, "R"), read_channel(*in, "G"), read_channel(*in, "B")};
  const postfx::Plane depth = read_channel(*in, "Z");

  postfx::DofSettings settings;  // the default method, its default quality, the best SIMD target
  settings.method = postfx::default_method().name;
  settings.coc.lens = {.focal_length_mm = 50,
                       .f_number = argc > 4 ? std::stof(argv[4]) : 2.0f,
                       .focus_m = argc > 3 ? std::stof(argv[3]) : 5.0f,
                       .sensor_width_mm = 36};
  // For a still, a clamp that cuts nothing; a game sets one fixed clamp instead.
  settings.coc.max_coc_px = postfx::physical_max_coc(settings.coc.lens, depth.view());
  postfx::DepthOfField dof(settings);  // throws std::invalid_argument on bad settings

  postfx::RgbImage out(color.width(), color.height());
  postfx::PassTimes times;
  dof.apply(color.view(), depth.view(), out.view(), &times);
  write_rgb_exr(argv[2], out.view());
  std::printf("%s: %dx%d, %s on %s, %.1f ms\n", argv[2], out.width(), out.height(),
              postfx::describe(postfx::default_method(), settings.params).c_str(),
              postfx::to_string(dof.target()), times.total_ms());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "postfx_exr: %s\n", e.what());
  return 1;
}
