// dof apply: the whole depth-of-field chain on a colour image and its depth map.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include "aperture_flags.h"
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

// A switch that is on by default is offered as --no-NAME (so --no-halo-fix turns the fix off).
std::string flag_name(const postfx::ParamSpec& p) {
  return p.kind == postfx::ParamKind::Switch && p.default_value != 0 ? "no-" + p.name : p.name;
}

// Which methods take a flag: a flag's name may be shared by several methods' parameters.
std::vector<const postfx::MethodInfo*> methods_with_flag(const std::string& flag) {
  std::vector<const postfx::MethodInfo*> out;
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::ParamSpec& p : m->params)
      if (flag_name(p) == flag) out.push_back(m);
  return out;
}

// One flag per method parameter, under a heading per method, generated from the registry.
void add_method_flags(std::vector<Flag>& flags) {
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::ParamSpec& p : m->params) {
      const std::string name = flag_name(p);
      if (methods_with_flag(name).front() != m) continue;  // declared under its first method
      std::string help = p.help;  // the registry's line says the range and unit
      if (p.kind == postfx::ParamKind::Switch)
        help = (p.default_value != 0 ? "turn off: " : "turn on: ") + help;
      std::string others;
      for (const postfx::MethodInfo* o : methods_with_flag(name))
        if (o != m) others += (others.empty() ? "" : ", ") + o->name;
      if (!others.empty()) help += "; also " + others;
      const bool is_switch = p.kind == postfx::ParamKind::Switch;
      flags.push_back({name,
                       is_switch                             ? ""
                       : p.kind == postfx::ParamKind::Number ? "X"
                                                             : "N",
                       is_switch ? "off" : format_number(p.default_value), help,
                       "Flags of --method " + m->name});
    }
}

std::vector<Flag> apply_flags() {
  const postfx::DofSettings d;
  const auto n = [](double v) { return format_number(v); };
  const std::string io = "Input and output", lens = "Lens (thin-lens model unless --focal-range)",
                    blur = "Blur", run = "Execution";
  std::vector<Flag> flags = {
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
      {"accept-non-finite", "", "off",
       "take NaN or infinite colour and NaN or negative depth instead of refusing the file: "
       "the depth of field sanitises them (NaN colour as 0, colour held to +-65504, bad depth "
       "as sky)",
       io},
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
      {"max-coc", "PX", "auto",
       "clamp on the CoC diameter, full-res pixels (0..256); auto: with the thin lens, the "
       "largest CoC the lens gives this depth image (nothing clamped), with --focal-range " +
           n(d.coc.max_coc_px),
       lens},
      {"method", "NAME", d.method,
       "blur: " + postfx::method_names() + " (each with its flags below)", blur},
      {"preset", "NAME", "",
       "a named set of the method's parameters (below); flags given as well override it", blur},
      {"threads", "N", n(d.threads), "worker threads, 0..256; 0 = one per hardware thread", run},
      {"target", "NAME", postfx::to_string(d.target),
       "implementation: best, scalar, hwy-scalar, sse4, avx2 or avx512", run},
      {"path", "NAME", "cpu",
       "cpu (the SIMD or scalar passes, --target) or gl (the same shaders on GL 4.5, headless "
       "EGL; pass times from GPU timer queries)",
       run},
  };
  for (const Flag& f : aperture_flags(lens)) flags.push_back(f);
  add_method_flags(flags);
  return flags;
}

const postfx::MethodInfo& parse_method(const std::string& s) {
  if (const postfx::MethodInfo* m = postfx::find_method(s)) return *m;
  throw UsageError("unknown method '" + s + "' (use " + postfx::method_names() + ")");
}

std::string preset_names(const postfx::MethodInfo& m) {
  std::string out;
  for (const postfx::Preset& p : m.presets) out += (out.empty() ? "" : ", ") + p.name;
  return out.empty() ? "none" : out;
}

// --preset, then the method's own flags over it; another method's flag is a usage error.
postfx::MethodParams parse_params(const Args& args, const postfx::MethodInfo& m,
                                  bool method_given) {
  postfx::MethodParams params;
  if (args.has("preset")) {
    const std::string name = args.text("preset");
    const postfx::Preset* preset = postfx::find_preset(m, name);
    if (!preset) {
      std::string hint;
      for (const postfx::MethodInfo* o : postfx::methods())
        if (o != &m && postfx::find_preset(*o, name))
          hint = method_given ? "" : "; it is " + o->name + "'s: add --method " + o->name;
      throw UsageError("unknown preset '" + name + "' for " + m.name + " (use " + preset_names(m) +
                       ")" + hint);
    }
    params = preset->values;
  }
  for (const postfx::MethodInfo* o : postfx::methods())
    for (const postfx::ParamSpec& p : o->params) {
      const std::string flag = flag_name(p);
      if (o == &m || !args.has(flag) || postfx::find_param(m, p.name)) continue;
      throw UsageError("--" + flag + " is a flag of " + o->name + ", not of " + m.name +
                       " (give --method " + o->name + ")");
    }
  for (const postfx::ParamSpec& p : m.params) {
    const std::string flag = flag_name(p);
    if (!args.has(flag)) continue;
    switch (p.kind) {
      case postfx::ParamKind::Integer:
      case postfx::ParamKind::OddInteger: params[p.name] = args.integer(flag); break;
      case postfx::ParamKind::Number:
        args.number(flag);  // its check and message; the value as a double, not rounded to float
        params[p.name] = std::stod(args.text(flag));
        break;
      case postfx::ParamKind::Switch: params[p.name] = p.default_value != 0 ? 0 : 1; break;
    }
  }
  return params;
}

postfx::Target parse_target(const std::string& s) {
  for (postfx::Target t : kAllTargets)
    if (s == postfx::to_string(t)) return t;
  throw UsageError("unknown target '" + s +
                   "' (use best, scalar, hwy-scalar, sse4, avx2 or avx512)");
}

// "  NAME      summary" per method, for --help.
std::string method_list() {
  std::string out;
  for (const postfx::MethodInfo* m : postfx::methods()) {
    std::string line = "  " + m->name;
    line.resize(std::max<std::size_t>(line.size() + 2, 12), ' ');
    out += line + m->summary + "\n";
    if (!m->presets.empty())
      out += std::string(line.size(), ' ') + "presets (--preset): " + preset_names(*m) + "\n";
  }
  if (!out.empty()) out.pop_back();  // help() ends the description with its own newline
  return out;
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
                         "when complete).\n\nMethods (--method NAME; each one's parameters "
                         "are flags, listed under it below):\n" +
                             method_list())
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
  s.coc.lens.aperture = parse_aperture(args);
  if (args.has("focal-range")) {
    s.coc.model = postfx::CocModelKind::FocalRange;
    s.coc.focal_range_m = args.number("focal-range");
  }
  const bool auto_max_coc = args.text("max-coc") == "auto";
  if (!auto_max_coc) s.coc.max_coc_px = args.number("max-coc");
  const postfx::MethodInfo& method = parse_method(args.text("method"));
  s.method = method.name;
  s.params = parse_params(args, method, args.has("method"));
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
  const bool accept_bad = args.has("accept-non-finite");
  const postfx::RgbImage color = read_color(color_path, encoding, &info, accept_bad);
  std::string depth_channel;
  long long bad_depth = 0;
  const postfx::Plane depth = read_depth(depth_src, &depth_channel, accept_bad, &bad_depth);
  if (info.non_finite > 0 || bad_depth > 0)
    std::fprintf(stderr,
                 "dof apply: warning: %lld non-finite colour values and %lld NaN or negative "
                 "depths accepted (--accept-non-finite); sanitised by the depth of field\n",
                 info.non_finite, bad_depth);
  if (depth.width() != color.width() || depth.height() != color.height())
    throw RuntimeError("colour is " + std::to_string(color.width()) + "x" +
                       std::to_string(color.height()) + " but depth is " +
                       std::to_string(depth.width()) + "x" + std::to_string(depth.height()) +
                       "; they must be the same size");

  // The physical clamp: what this lens needs for this frame's depths, so no blur is cut.
  const bool thin_lens = s.coc.model == postfx::CocModelKind::ThinLens;
  if (auto_max_coc && thin_lens)
    s.coc.max_coc_px = postfx::physical_max_coc(s.coc.lens, depth.view());
  if (std::string err = postfx::validate(s); !err.empty()) throw UsageError(err);
  const std::size_t clamped =
      thin_lens ? postfx::clamped_pixels(s.coc.lens, depth.view(), s.coc.max_coc_px) : 0;
  if (clamped > 0)
    std::fprintf(
        stderr,
        "dof apply: warning: the CoC clamp of %s px cuts the blur of %zu pixels (%.1f %%); "
        "--max-coc auto clamps nothing\n",
        format_number(s.coc.max_coc_px).c_str(), clamped,
        100.0 * static_cast<double>(clamped) /
            (static_cast<double>(depth.width()) * depth.height()));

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
              postfx::describe(method, s.params).c_str(), coc_summary(s.coc).c_str(),
              format_number(s.coc.max_coc_px).c_str());
  std::printf("  colour %s (%s%s%s), depth channel %s\n", color_path.c_str(), info.format.c_str(),
              info.decoded_srgb ? ", decoded from sRGB" : ", linear", info.grey ? ", grey" : "",
              depth_channel.c_str());
  std::printf("  %s\n", runs_on.c_str());
  for (const postfx::PassTime& p : t.passes)
    std::printf("  %-11s %9.3f ms\n", p.name.c_str(), p.ms);
  std::printf("  %-11s %9.3f ms\n", "total", t.total_ms());
  std::printf("wrote %s (%s)\n", out_path.c_str(), describe(kind));
  return 0;
}

}  // namespace dofcli
