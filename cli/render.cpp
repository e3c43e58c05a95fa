// dof render: a glTF scene through the software deferred renderer to linear EXR colour and
// depth in metres, ready for `dof apply`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "engine/renderer.h"
#include "engine/scene.h"
#include "gl_commands.h"
#include "image_io.h"
#include "postfx/dof.h"
#include "scene_view.h"

namespace dofcli {
namespace {

// "coc" is drawn here, not by the engine (which knows nothing of depth of field): the depth
// pass, then postfx's CoC pass with the lens flags, then a colour map.
engine::Shading parse_shading(const std::string& s) {
  if (s == "coc") return engine::Shading::Depth;
  if (s == "lit") return engine::Shading::Lit;
  if (s == "unlit") return engine::Shading::Unlit;
  if (s == "depth") return engine::Shading::Depth;
  if (s == "normal") return engine::Shading::Normal;
  throw UsageError("--shading must be lit, unlit, depth, normal or coc, not '" + s + "'");
}

}  // namespace

int run_render(std::span<const std::string> argv_in) {
  // The scene comes first (dof render SCENE --out ...), or as --scene FILE anywhere.
  std::vector<std::string> argv(argv_in.begin(), argv_in.end());
  const std::string leading_scene = take_leading_scene(argv);
  const std::string output = "Output", image = "Image", lens = "Camera and lens", run = "Run";
  std::vector<Flag> flags = scene_input_flags();
  for (Flag f : std::vector<Flag>{
           {"out", "FILE", "",
            "colour output: .exr keeps linear HDR (with depth as channel Z unless --depth-out "
            "is given); .png/.jpg is tone-mapped sRGB (required)",
            output},
           {"depth-out", "FILE", "", "depth to a separate .exr (one channel Z, metres, +inf = sky)",
            output},
           {"half", "", "off", "write the colour as 16-bit half (depth stays 32-bit float)",
            output},
       })
    flags.push_back(f);
  for (const Flag& f : image_flags()) flags.push_back(f);
  flags.push_back({"shading", "MODE", "lit",
                   "lit (Lambert + Blinn-Phong, ambient, sky) | unlit (base colour + emissive) | "
                   "depth | normal | coc (thin-lens CoC from the lens flags: green in focus, red "
                   "behind, blue in front, full colour at --max-coc)",
                   image});
  for (const Flag& f : camera_flags()) flags.push_back(f);
  for (Flag f : std::vector<Flag>{
           {"f-number", "N", "2", "aperture for --shading coc", lens},
           {"focus", "M", "5", "focus distance for --shading coc, metres", lens},
           {"max-coc", "PX", "32", "CoC diameter of full colour in --shading coc, pixels", lens},
           {"threads", "N", "0", "render threads, 0 = one per hardware thread", run},
           {"frames", "N", "1", "render N times (the first warms caches) and report the median",
            run},
           {"path", "NAME", "cpu",
            "cpu (the software renderer) or gl (GL 4.5 rasteriser G-buffer and the same light "
            "pass as GLSL, headless EGL; times from GPU timer queries)",
            run},
       })
    flags.push_back(f);
  Args args(flags);
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof render SCENE.gltf|SCENE.glb --out FILE.exr [flags]",
                         "Renders a glTF 2.0 scene with the tile-based software deferred "
                         "renderer: linear HDR colour and depth in\nmetres along the view axis. "
                         "The output feeds `dof apply --color FILE.exr --depth FILE.exr`.\n"
                         "The camera is the scene's first camera unless --camera-position and "
                         "--camera-target are given.")
                   .c_str(),
               stdout);
    return 0;
  }
  const std::string scene_path =
      scene_path_of(args, leading_scene, "dof render SCENE.glb --out FILE.exr");
  const std::string out = args.required("out");
  const bool half = args.has("half");
  const OutputKind kind = output_kind(out, half);
  const bool separate_depth = args.has("depth-out");
  const std::string depth_out = args.text("depth-out");
  if (separate_depth && output_kind(depth_out, false) != OutputKind::ExrFloat)
    throw UsageError("--depth-out must be an .exr file");
  const int threads = args.integer("threads");
  if (threads < 0 || threads > 256) throw UsageError("--threads must be 0..256");
  const int frames = args.integer("frames");
  if (frames < 1 || frames > 1000) throw UsageError("--frames must be 1..1000");
  const engine::Shading shading = parse_shading(args.text("shading"));
  const std::string path = args.text("path");
  if (path != "cpu" && path != "gl")
    throw UsageError("unknown path '" + path + "' (use cpu or gl)");
  check_output_path(out, "out", {scene_path});
  if (separate_depth) {
    check_output_path(depth_out, "depth-out", {scene_path, out});
  }
  SceneView view = load_scene_view(args, scene_path, "dof render");
  const engine::Scene& scene = view.scene;
  const engine::Camera& camera = view.camera;
  const int width = view.width, height = view.height;
  const double load_ms = view.load_ms;

  engine::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.shading = shading;
  settings.environment.exposure = std::exp2(args.number("exposure"));
  const bool coc_view = args.text("shading") == "coc";
  postfx::DofSettings coc_settings;
  if (coc_view) {
    coc_settings.coc.lens.focal_length_mm = lens_focal_length_mm(args, view);
    coc_settings.coc.lens.sensor_width_mm = args.number("sensor-width");
    coc_settings.coc.lens.f_number = args.number("f-number");
    coc_settings.coc.lens.focus_m = args.number("focus");
    coc_settings.coc.max_coc_px = args.number("max-coc");
    const std::string why = postfx::validate(coc_settings);
    if (!why.empty()) throw UsageError(why);
  }
  engine::Frame frame;
  std::vector<engine::RenderStats> runs;
  std::vector<double> totals;
  std::string gl_report;
  if (path == "gl") {
    gl_report = render_on_gl(scene, camera, settings, frames, frame);
    runs.emplace_back().triangles_in = scene.triangle_count();
    totals.push_back(0.0);
  }
  std::optional<engine::Renderer> cpu;
  if (path == "cpu") cpu.emplace(scene, threads);
  for (int i = 0; cpu && i < frames; ++i) {
    engine::Renderer& renderer = *cpu;
    renderer.render(camera, settings, frame);
    runs.push_back(renderer.stats());
    const auto& s = runs.back();
    totals.push_back(s.setup_ms + s.raster_ms + s.light_ms);
  }
  std::vector<std::size_t> order(totals.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return totals[a] < totals[b]; });
  const engine::RenderStats& s = runs[order[order.size() / 2]];

  postfx::ConstRgbView rgb = frame.color();
  postfx::RgbImage coc_image;
  if (coc_view) {
    postfx::Plane coc(width, height);
    postfx::coc_map(coc_settings.coc, frame.depth_view(), coc.view());
    coc_image = postfx::RgbImage(width, height);
    const float full = coc_settings.coc.max_coc_px;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const float c = coc.at(x, y);  // signed diameter, near < 0 < far
        const float t = std::min(1.0f, std::abs(c) / full);
        const bool sharp = std::abs(c) <= 1.0f;  // where the composite keeps the sharp pixel
        coc_image.c[0].at(x, y) = sharp ? 0.0f : (c > 0 ? t : 0.0f);
        coc_image.c[1].at(x, y) = sharp ? 1.0f : 0.0f;
        coc_image.c[2].at(x, y) = sharp ? 0.0f : (c < 0 ? t : 0.0f);
      }
    rgb = coc_image.view();
  }
  if (kind == OutputKind::Ldr8 || separate_depth) {
    write_rgb(out, rgb, kind);
    if (separate_depth) {
      try {
        write_plane_exr(depth_out, frame.depth_view(), "Z");
      } catch (...) {
        std::error_code ec;
        std::filesystem::remove(out, ec);  // both or neither
        throw;
      }
    }
  } else {
    write_rgbz_exr(out, rgb, frame.depth_view(), half);
  }
  std::printf("scene %s: %zu triangles, %zu meshes, %zu lights (loaded in %.1f ms)\n",
              scene_path.c_str(), s.triangles_in, scene.meshes.size(), scene.lights.size(),
              load_ms);
  if (cpu)
    std::printf(
        "frame %dx%d, %d threads%s: setup+binning %.2f ms, raster+G-buffer %.2f ms, light %.2f ms, "
        "total %.2f ms (%zu triangles after clipping and culling, %zu tiles)\n",
        width, height, cpu->threads(), frames > 1 ? ", median" : "", s.setup_ms, s.raster_ms,
        s.light_ms, s.setup_ms + s.raster_ms + s.light_ms, s.triangles_setup, s.tiles);
  else
    std::printf("frame %dx%d, %s\n", width, height, gl_report.c_str());
  if (kind == OutputKind::Ldr8 && !separate_depth)
    std::printf("wrote %s (%s; no depth: give --depth-out FILE.exr for it)\n", out.c_str(),
                describe(kind));
  else if (separate_depth)
    std::printf("wrote %s (%s) and %s (depth Z, metres, +inf = sky)\n", out.c_str(), describe(kind),
                depth_out.c_str());
  else
    std::printf("wrote %s (%s with depth channel Z, metres, +inf = sky)\n", out.c_str(),
                describe(kind));
  return 0;
}

}  // namespace dofcli
