// dof apply: the whole depth-of-field chain on a colour image and its depth map.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include "args.h"
#include "commands.h"
#include "gl_commands.h"
#include "image_io.h"
#include "postfx/dof.h"

namespace dofcli {
namespace {

constexpr postfx::Target kAllTargets[] = {postfx::Target::Best,      postfx::Target::Scalar,
                                          postfx::Target::HwyScalar, postfx::Target::Sse4,
                                          postfx::Target::Avx2,      postfx::Target::Avx512};
constexpr postfx::Method kAllMethods[] = {postfx::Method::Poisson, postfx::Method::Gaussian,
                                          postfx::Method::Circular};

std::vector<Flag> apply_flags() {
  const postfx::DofSettings d;
  const auto n = [](double v) { return format_number(v); };
  const std::string io = "Input and output", lens = "Lens (thin-lens model unless --focal-range)",
                    blur = "Blur", run = "Execution";
  return {
      {"color", "FILE", "",
       "colour image, any format OpenImageIO reads; R, G, B by name, else the first three "
       "channels; one channel is grey (required)",
       io},
      {"depth", "FILE[:CHANNEL]", "",
       "depth in metres along the view axis, float (EXR), +inf = sky; channel Z if present, "
       "else the first; may be the --color file (required)",
       io},
      {"out", "FILE", "",
       ".exr: linear HDR float (half with --half); .png/.jpg/.jpeg/.tif/.tiff: tone-mapped "
       "8-bit sRGB (see --exposure); must not be an input (required)",
       io},
      {"srgb", "", "off",
       "colour input is sRGB-encoded: decode it. Default: 8/16-bit integer files (PNG, JPEG, "
       "TIFF) are decoded as sRGB, float/half files (EXR) taken as linear",
       io},
      {"linear", "", "off", "colour input is linear whatever its pixel type: do not decode", io},
      {"half", "", "off", "write EXR output as 16-bit half (clamped to +-65504), not 32-bit float",
       io},
      {"exposure", "EV", "0",
       "8-bit output only: tone map = colour x 2^EV, clamp to [0, 1], sRGB encode", io},
      {"focal-length", "MM", n(d.coc.lens.focal_length_mm), "lens focal length, millimetres", lens},
      {"f-number", "N", n(d.coc.lens.f_number), "aperture f-number (> 0)", lens},
      {"focus", "M", n(d.coc.lens.focus_m),
       "focus distance, metres (thin lens: beyond the focal length)", lens},
      {"sensor-width", "MM", n(d.coc.lens.sensor_width_mm),
       "sensor width, millimetres, spanning the image width", lens},
      {"focal-range", "M", "off",
       "artist model instead of the thin lens: the CoC grows linearly from 0 at --focus to "
       "--max-coc at this many metres from it",
       lens},
      {"max-coc", "PX", n(d.coc.max_coc_px), "clamp on the CoC diameter, full-res pixels (0..256)",
       lens},
      {"method", "NAME", postfx::to_string(d.method), "blur: poisson, gaussian or circular", blur},
      {"components", "N", n(d.circular_components), "circular: kernel components, 1..6", blur},
      {"radius", "N", n(d.circular_radius),
       "circular: taps either side of the centre, 1..64 (2N+1 taps per pass)", blur},
      {"points", "N", n(d.poisson_points), "poisson: samples in the disc, 12..64", blur},
      {"no-halo-fix", "", "off",
       "poisson: plain average instead of the depth-aware weights that stop sharp foreground "
       "bleeding onto the background",
       blur},
      {"taps", "N", n(d.gaussian_taps), "gaussian: taps per pass, odd, 3..63", blur},
      {"sigma", "S", n(d.gaussian_sigma), "gaussian: sigma in CoC radii, (0.05, 4]", blur},
      {"threads", "N", n(d.threads), "worker threads, 0..256; 0 = one per hardware thread", run},
      {"target", "NAME", postfx::to_string(d.target),
       "implementation: best, scalar, hwy-scalar, sse4, avx2 or avx512", run},
      {"path", "NAME", "cpu",
       "cpu (the SIMD or scalar passes, --target) or gl (the same shaders on GL 4.5, headless "
       "EGL; pass times from GPU timer queries)",
       run},
  };
}

postfx::Method parse_method(const std::string& s) {
  for (postfx::Method m : kAllMethods)
    if (s == postfx::to_string(m)) return m;
  throw UsageError("unknown method '" + s + "' (use poisson, gaussian or circular)");
}

postfx::Target parse_target(const std::string& s) {
  for (postfx::Target t : kAllTargets)
    if (s == postfx::to_string(t)) return t;
  throw UsageError("unknown target '" + s +
                   "' (use best, scalar, hwy-scalar, sse4, avx2 or avx512)");
}

std::string method_summary(const postfx::DofSettings& s) {
  switch (s.method) {
    case postfx::Method::Circular:
      return "circular (" + std::to_string(s.circular_components) + " components, radius " +
             std::to_string(s.circular_radius) + ")";
    case postfx::Method::Gaussian:
      return "gaussian (" + std::to_string(s.gaussian_taps) + " taps, sigma " +
             format_number(s.gaussian_sigma) + ")";
    case postfx::Method::Poisson:
      return "poisson (" + std::to_string(s.poisson_points) + " points, " +
             (s.poisson_depth_aware ? "depth-aware" : "no halo fix") + ")";
  }
  return "?";
}

std::string coc_summary(const postfx::CocSettings& c) {
  if (c.model == postfx::CocModelKind::FocalRange)
    return "focal range " + format_number(c.focal_range_m) + " m around focus " +
           format_number(c.lens.focus_m) + " m";
  return format_number(c.lens.focal_length_mm) + " mm f/" + format_number(c.lens.f_number) +
         ", focus " + format_number(c.lens.focus_m) + " m, sensor " +
         format_number(c.lens.sensor_width_mm) + " mm";
}

}  // namespace

int run_apply(std::span<const std::string> argv) {
  Args args(apply_flags());
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof apply --color FILE --depth FILE[:CHANNEL] --out FILE [flags]",
                         "Depth of field on a linear colour image and its depth map: CoC, "
                         "quarter-res downsample, blur,\ncomposite. Prints each pass's time, the "
                         "target and the thread count.\nExit status: 0 done, 1 runtime failure "
                         "(files, data), 2 usage error; on failure no output file is\nwritten "
                         "(the image goes to a temporary file in the output's folder, renamed "
                         "when complete).")
                   .c_str(),
               stdout);
    return 0;
  }
  const std::string color_path = args.required("color");
  const DepthSource depth_src = parse_depth_source(args.required("depth"));
  const std::string out_path = args.required("out");
  if (args.has("srgb") && args.has("linear")) throw UsageError("--srgb and --linear conflict");
  const Encoding encoding = args.has("srgb")     ? Encoding::Srgb
                            : args.has("linear") ? Encoding::Linear
                                                 : Encoding::Auto;

  postfx::DofSettings s;
  s.coc.lens.focal_length_mm = args.number("focal-length");
  s.coc.lens.f_number = args.number("f-number");
  s.coc.lens.focus_m = args.number("focus");
  s.coc.lens.sensor_width_mm = args.number("sensor-width");
  if (args.has("focal-range")) {
    s.coc.model = postfx::CocModelKind::FocalRange;
    s.coc.focal_range_m = args.number("focal-range");
  }
  s.coc.max_coc_px = args.number("max-coc");
  s.method = parse_method(args.text("method"));
  s.circular_components = args.integer("components");
  s.circular_radius = args.integer("radius");
  s.poisson_points = args.integer("points");
  s.poisson_depth_aware = !args.has("no-halo-fix");
  s.gaussian_taps = args.integer("taps");
  s.gaussian_sigma = args.number("sigma");
  s.threads = args.integer("threads");
  s.target = parse_target(args.text("target"));
  const float exposure = args.number("exposure");
  if (std::string err = postfx::validate(s); !err.empty()) throw UsageError(err);
  const OutputKind kind = output_kind(out_path, args.has("half"));
  if (args.has("exposure") && kind != OutputKind::Ldr8)
    throw UsageError("--exposure applies to 8-bit output only; EXR output stays linear");
  check_output_path(out_path, "out", {color_path, depth_src.path});

  const std::string path = args.text("path");
  if (path != "cpu" && path != "gl")
    throw UsageError("unknown path '" + path + "' (use cpu or gl)");
  if (path == "gl" && args.has("target")) throw UsageError("--target applies to --path cpu only");

  if (s.target != postfx::Target::Best) {
    const auto avail = postfx::available_targets();
    if (std::find(avail.begin(), avail.end(), s.target) == avail.end()) {
      std::string names;
      for (postfx::Target t : avail) names += std::string(names.empty() ? "" : ", ") + to_string(t);
      throw RuntimeError(std::string("target ") + to_string(s.target) +
                         " is not available on this CPU or in this build (available: " + names +
                         ")");
    }
  }

  ColorInfo info;
  const postfx::RgbImage color = read_color(color_path, encoding, &info);
  std::string depth_channel;
  const postfx::Plane depth = read_depth(depth_src, &depth_channel);
  if (depth.width() != color.width() || depth.height() != color.height())
    throw RuntimeError("colour is " + std::to_string(color.width()) + "x" +
                       std::to_string(color.height()) + " but depth is " +
                       std::to_string(depth.width()) + "x" + std::to_string(depth.height()) +
                       "; they must be the same size");

  postfx::RgbImage out(color.width(), color.height());
  postfx::PassTimes t;
  std::string runs_on;
  if (path == "gl") {
    runs_on = "GL path: " + apply_on_gl(s, color.view(), depth.view(), out.view(), &t) +
              " (GPU timer queries)";
  } else {
    postfx::DepthOfField dof(s);
    dof.apply(color.view(), depth.view(), out.view(), &t);
    const int threads = s.threads > 0
                            ? s.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    runs_on = std::string("target ") + postfx::to_string(dof.target()) + ", " +
              std::to_string(threads) + " thread" + (threads == 1 ? "" : "s");
  }
  write_rgb(out_path, out.view(), kind, exposure);

  std::printf("dof apply: %dx%d, %s, %s, max CoC %s px\n", color.width(), color.height(),
              method_summary(s).c_str(), coc_summary(s.coc).c_str(),
              format_number(s.coc.max_coc_px).c_str());
  std::printf("  colour %s (%s%s%s), depth channel %s\n", color_path.c_str(), info.format.c_str(),
              info.decoded_srgb ? ", decoded from sRGB" : ", linear", info.grey ? ", grey" : "",
              depth_channel.c_str());
  std::printf("  %s\n", runs_on.c_str());
  const std::pair<const char*, double> rows[] = {
      {"coc", t.coc_ms},       {"downsample", t.downsample_ms}, {"blur x", t.blur_x_ms},
      {"blur y", t.blur_y_ms}, {"composite", t.composite_ms},   {"total", t.total_ms()}};
  for (const auto& [name, ms] : rows) std::printf("  %-11s %9.3f ms\n", name, ms);
  std::printf("wrote %s (%s)\n", out_path.c_str(), describe(kind));
  return 0;
}

}  // namespace dofcli
