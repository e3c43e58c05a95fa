// dof convert: one image to another format through the same reading, tone mapping and atomic
// writing as dof apply (e.g. an HDR EXR to a viewable PNG).
#include <cstdio>
#include <string>

#include "args.h"
#include "commands.h"
#include "image_io.h"

namespace dofcli {

int run_convert(std::span<const std::string> argv) {
  Args args({
      {"in", "FILE", "", "input image, read as dof apply reads --color (required)"},
      {"out", "FILE", "",
       ".exr: linear float (half with --half); .png/.jpg/.jpeg/.tif/.tiff: tone-mapped 8-bit "
       "sRGB (required)"},
      {"srgb", "", "off", "input is sRGB-encoded whatever its pixel type"},
      {"linear", "", "off",
       "input is linear whatever its pixel type (default: integer files sRGB, float linear)"},
      {"half", "", "off", "write EXR output as 16-bit half, not 32-bit float"},
      {"exposure", "EV", "0",
       "8-bit output only: tone map = colour x 2^EV, clamp to [0, 1], sRGB encode"},
  });
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof convert --in FILE --out FILE [flags]",
                         "Converts an image: EXR output keeps linear HDR, 8-bit output is "
                         "exposed, clamped and sRGB-encoded.")
                   .c_str(),
               stdout);
    return 0;
  }
  const std::string in_path = args.required("in"), out_path = args.required("out");
  if (args.has("srgb") && args.has("linear")) throw UsageError("--srgb and --linear conflict");
  const Encoding encoding = args.has("srgb")     ? Encoding::Srgb
                            : args.has("linear") ? Encoding::Linear
                                                 : Encoding::Auto;
  const float exposure = args.number("exposure");
  const OutputKind kind = output_kind(out_path, args.has("half"));
  if (args.has("exposure") && kind != OutputKind::Ldr8)
    throw UsageError("--exposure applies to 8-bit output only; EXR output stays linear");
  check_output_path(out_path, "out", {in_path});
  const postfx::RgbImage img = read_color(in_path, encoding);
  write_rgb(out_path, img.view(), kind, exposure);
  std::printf("wrote %s (%dx%d, %s)\n", out_path.c_str(), img.width(), img.height(),
              describe(kind));
  return 0;
}

}  // namespace dofcli
