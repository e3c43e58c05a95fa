// dof example: writes the project's example frame (assets/example_scene.h) as a linear colour
// image and a depth EXR in metres.
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "args.h"
#include "commands.h"
#include "example_scene.h"
#include "image_io.h"

namespace dofcli {

int run_example(std::span<const std::string> argv) {
  const assets::ExampleFrameOptions d;
  Args args({
      {"out-color", "FILE", "",
       "colour output: .exr keeps linear HDR float (half with --half); .png etc. is "
       "tone-mapped 8-bit sRGB (required)"},
      {"out-depth", "FILE", "",
       "depth output, .exr, one float channel Z: metres along the view axis, +inf for sky "
       "(required)"},
      {"width", "PX", format_number(d.width), "image width, pixels (e.g. 480 for a small frame)"},
      {"height", "PX", format_number(d.height), "image height, pixels (e.g. 270)"},
      {"samples", "N", format_number(d.samples),
       "colour samples per pixel per axis, 1..16 (N x N rays); depth is the pixel centre's"},
      {"threads", "N", format_number(d.threads), "render threads, 0 = one per hardware thread"},
      {"half", "", "off", "write the colour EXR as 16-bit half instead of 32-bit float"},
  });
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof example --out-color FILE.exr --out-depth FILE.exr [flags]",
                         "Ray-casts the example scene analytically (deterministic): checkered "
                         "ground to the horizon, a red sphere\nat 1.5 m, a checkered box and a "
                         "striped sphere at 5 m, a green sphere and a blue box at 20 m,\nnine "
                         "tiny lights 40x brighter than white at ~40 m, and a dusk sky. Camera: "
                         "50 mm lens, 36 mm\nsensor, 0.5 m above the ground, so dof apply's "
                         "defaults (focus 5 m) frame it as intended.")
                   .c_str(),
               stdout);
    return 0;
  }
  const std::string color_path = args.required("out-color");
  const std::string depth_path = args.required("out-depth");
  assets::ExampleFrameOptions opt;
  opt.width = args.integer("width");
  opt.height = args.integer("height");
  opt.samples = args.integer("samples");
  opt.threads = args.integer("threads");
  if (opt.width < 1 || opt.width > 16384 || opt.height < 1 || opt.height > 16384)
    throw UsageError("--width and --height must be 1..16384");
  if (opt.samples < 1 || opt.samples > 16) throw UsageError("--samples must be 1..16");
  if (opt.threads < 0 || opt.threads > 256) throw UsageError("--threads must be 0..256");
  const OutputKind kind = output_kind(color_path, args.has("half"));
  if (output_kind(depth_path, false) != OutputKind::ExrFloat)
    throw UsageError("--out-depth must be an .exr file");
  {
    std::error_code ec;
    if (std::filesystem::weakly_canonical(color_path, ec) ==
        std::filesystem::weakly_canonical(depth_path, ec))
      throw UsageError("--out-color and --out-depth must be different files");
  }
  check_output_path(color_path, "out-color", {});
  check_output_path(depth_path, "out-depth", {});

  const assets::ExampleFrame frame = assets::render_example_frame(opt);
  write_rgb(color_path, frame.color.view(), kind);
  try {
    write_plane_exr(depth_path, frame.depth.view(), "Z");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(color_path, ec);  // both or neither
    throw;
  }
  std::printf("wrote %s (%dx%d, %s) and %s (depth Z, metres, +inf = sky)\n", color_path.c_str(),
              opt.width, opt.height, describe(kind), depth_path.c_str());
  return 0;
}

}  // namespace dofcli
