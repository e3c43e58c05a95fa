// dof apply: the whole depth-of-field chain on a colour image and its depth map.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "aperture_flags.h"
#include "args.h"
#include "commands.h"
#include "engine/scene.h"
#include "gl_commands.h"
#include "image_io.h"
#include "postfx/dof.h"
#include "scene_view.h"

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
      {"color", "FILE[:LAYER]", "",
       "colour image, any format OpenImageIO reads: R, G, B by name, or in a multilayer EXR "
       "(Blender's <view layer>.<pass>.<channel>) the depth's view layer's Combined pass, "
       "else the only layer with R, G, B; LAYER names it (ViewLayer.Combined). A file "
       "without such names: its first three channels; one channel is grey (required)",
       io},
      {"depth", "FILE[:CHANNEL]", "",
       "depth in metres along the view axis, float (EXR), +inf or >= 1e10 (Blender's "
       "background) = sky: channel Z, else the one depth pass (ViewLayer.Depth.Z, depth.Z), "
       "else a file's only channel; may be the --color file (required)",
       io},
      {"layer", "NAME", "",
       "the view layer to take colour and depth from when a multilayer EXR has several "
       "(NAME.Combined, NAME.Depth.Z)",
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
      {"camera", "FILE", "",
       "the glTF scene (.gltf/.glb) whose camera rendered the image (its default scene's "
       "first camera; its aspectRatio must be the image's): the field of view sets the "
       "focal length for --sensor-width, or the sensor width for --focal-length or the "
       "EXR's Lens metadata; then only --f-number and --focus are left",
       lens},
      {"focal-length", "MM", n(d.coc.lens.focal_length_mm),
       "lens focal length, millimetres; default: the Lens metadata Blender stamps into its "
       "renders (Output > Metadata > Lens), else " +
           n(d.coc.lens.focal_length_mm),
       lens},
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
         format_number(c.lens.sensor_width_mm) + " mm, aperture " +
         describe_aperture(c.lens.aperture);
}

// The camera of --camera: its field of view and aspect, and its name for the summary.
struct SceneCamera {
  float yfov = 0, aspect = 0;  // aspect 0: the glTF camera leaves it to the image
  std::string name, path;
};

SceneCamera load_camera(const std::string& path) {
  engine::Scene scene;
  try {
    scene = engine::load_gltf(path);
  } catch (const engine::SceneError& e) {
    throw RuntimeError(std::string("--camera: ") + e.what());
  }
  if (!scene.camera) {
    std::string why;
    for (const std::string& w : scene.warnings)
      if (w.find("camera") != std::string::npos) why += "; " + w;
    throw RuntimeError("--camera: scene '" + path + "' has no perspective camera" + why);
  }
  return {scene.camera->yfov, scene.camera->aspect,
          scene.camera->name.empty() ? "(unnamed)" : scene.camera->name, path};
}

// Fills in the lens's focal length and sensor width: the flags, else the camera's field of
// view for whichever of them is left (the other from its flag, the EXR's Lens metadata or the
// 36 mm default), else the Lens metadata and the defaults. Returns where each came from, or
// "" when both came from the flags or their defaults.
std::string resolve_lens(const Args& args, const std::optional<SceneCamera>& camera,
                         float lens_metadata_mm, int width, int height, postfx::ThinLens& lens) {
  const bool focal_flag = args.has("focal-length"), sensor_flag = args.has("sensor-width");
  const bool from_metadata = !focal_flag && lens_metadata_mm > 0;
  lens.focal_length_mm = from_metadata ? lens_metadata_mm : args.number("focal-length");
  lens.sensor_width_mm = args.number("sensor-width");
  std::string focal_from = focal_flag      ? "--focal-length"
                           : from_metadata ? "the EXR's Lens metadata"
                                           : "the default",
              sensor_from = sensor_flag ? "--sensor-width" : "the default";
  if (camera) {
    const float image_aspect = static_cast<float>(width) / static_cast<float>(height);
    if (camera->aspect > 0 && std::abs(camera->aspect / image_aspect - 1.0f) > 0.01f)
      throw RuntimeError("--camera: camera '" + camera->name + "' of '" + camera->path +
                         "' has aspect ratio " + format_number(camera->aspect) + ", the image (" +
                         std::to_string(width) + "x" + std::to_string(height) + ") " +
                         format_number(image_aspect) + ": it is not the camera that rendered it");
    const std::string fov = "the field of view of camera '" + camera->name + "' (" +
                            format_number(camera->yfov * 180.0 / 3.14159265358979) +
                            " deg vertical)";
    if (focal_flag || (from_metadata && !sensor_flag)) {
      lens.sensor_width_mm =
          sensor_width_for_fov_mm(lens.focal_length_mm, image_aspect, camera->yfov);
      sensor_from = fov;
    } else {
      lens.focal_length_mm =
          focal_length_for_fov_mm(lens.sensor_width_mm, image_aspect, camera->yfov);
      focal_from = fov;
    }
  }
  if (!camera && !from_metadata) return "";  // the flags and their defaults, as shown above
  return "focal length from " + focal_from + ", sensor width from " + sensor_from;
}

}  // namespace

int run_apply(std::span<const std::string> argv) {
  Args args(apply_flags());
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof apply --color FILE[:LAYER] --depth FILE[:CHANNEL] --out FILE [flags]",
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
  const ColorSource color_src = parse_color_source(args.required("color"));
  const std::string& color_path = color_src.path;
  const DepthSource depth_src = parse_depth_source(args.required("depth"));
  const std::string view_layer = args.text("layer");
  if (args.has("layer") && view_layer.empty()) throw UsageError("--layer wants a layer name");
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
  if (args.has("camera") && args.has("focal-range"))
    throw UsageError("--camera sets the thin lens; --focal-range has none");
  if (args.has("camera") && args.has("focal-length") && args.has("sensor-width"))
    throw UsageError(
        "--camera's field of view fixes the focal length for a sensor width: give "
        "--focal-length or --sensor-width, not both");
  const bool auto_max_coc = args.text("max-coc") == "auto";
  if (!auto_max_coc) s.coc.max_coc_px = args.number("max-coc");
  const postfx::MethodInfo& method = parse_method(args.text("method"));
  s.method = method.name;
  s.params = parse_params(args, method, args.has("method"));
  s.threads = args.integer("threads");
  s.target = parse_target(args.text("target"));
  const float exposure = args.number("exposure");
  {
    // Without --focal-length the focal length may come from --camera or the EXR's Lens
    // metadata, so the focus is checked against it once it is known (validate below).
    postfx::DofSettings early = s;
    postfx::ThinLens& l = early.coc.lens;
    if (!args.has("focal-length") && std::isfinite(l.focus_m) && l.focus_m > 0)
      l.focal_length_mm = std::min(l.focal_length_mm, 500.0f * l.focus_m);
    if (std::string err = postfx::validate(early); !err.empty()) throw UsageError(err);
  }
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

  std::optional<SceneCamera> camera;
  if (args.has("camera")) camera = load_camera(args.text("camera"));

  // In a multilayer EXR the colour is the Combined pass of the depth's layer.
  const bool accept_bad = args.has("accept-non-finite");
  ColorInfo info;
  const postfx::RgbImage color = read_color(color_src, encoding, &info, accept_bad, view_layer,
                                            depth_layer(depth_src, view_layer));
  DepthInfo depth_info;
  const postfx::Plane depth = read_depth(depth_src, &depth_info, accept_bad, view_layer);
  if (info.non_finite > 0 || depth_info.bad > 0)
    std::fprintf(stderr,
                 "dof apply: warning: %lld non-finite colour values and %lld NaN or negative "
                 "depths accepted (--accept-non-finite); sanitised by the depth of field\n",
                 info.non_finite, depth_info.bad);
  if (depth.width() != color.width() || depth.height() != color.height())
    throw RuntimeError("colour is " + std::to_string(color.width()) + "x" +
                       std::to_string(color.height()) + " but depth is " +
                       std::to_string(depth.width()) + "x" + std::to_string(depth.height()) +
                       "; they must be the same size");
  std::string lens_from;
  if (s.coc.model == postfx::CocModelKind::ThinLens) {
    float lens_metadata_mm = blender_lens_mm(color_path);
    if (lens_metadata_mm == 0) lens_metadata_mm = blender_lens_mm(depth_src.path);
    lens_from =
        resolve_lens(args, camera, lens_metadata_mm, color.width(), color.height(), s.coc.lens);
  }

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
  if (!lens_from.empty()) std::printf("  %s\n", lens_from.c_str());
  std::printf("  colour %s %s (%s%s%s), depth channel %s", color_path.c_str(),
              info.channels.c_str(), info.format.c_str(),
              info.decoded_srgb ? ", decoded from sRGB" : ", linear", info.grey ? ", grey" : "",
              depth_info.channel.c_str());
  if (depth_info.sky > 0)
    std::printf(" (%lld depths >= 1e10 m taken as sky: Blender's background)", depth_info.sky);
  std::printf("\n");
  std::printf("  %s\n", runs_on.c_str());
  for (const postfx::PassTime& p : t.passes)
    std::printf("  %-11s %9.3f ms\n", p.name.c_str(), p.ms);
  std::printf("  %-11s %9.3f ms\n", "total", t.total_ms());
  std::printf("wrote %s (%s)\n", out_path.c_str(), describe(kind));
  return 0;
}

}  // namespace dofcli
