// dof truth: the thin-lens ground truth of a glTF scene (engine/thin_lens.h), with the
// camera and lens flags of dof render and dof apply, cached by scene, camera, lens and size.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "aperture_flags.h"
#include "args.h"
#include "commands.h"
#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "image_io.h"
#include "scene_view.h"
#include "truth_cache.h"

namespace dofcli {

namespace fs = std::filesystem;

int run_truth(std::span<const std::string> argv_in) {
  std::vector<std::string> argv(argv_in.begin(), argv_in.end());
  const std::string leading_scene = take_leading_scene(argv);
  const std::string output = "Output", lens_group = "Camera and lens", run = "Run";
  std::vector<Flag> flags = scene_input_flags();
  flags.push_back({"out", "FILE", "",
                   "ground truth: .exr keeps linear HDR with the pinhole depth as channel Z; "
                   ".png/.jpg is tone-mapped sRGB (required)",
                   output});
  for (const Flag& f : image_flags()) flags.push_back(f);
  flags.push_back({"shading", "MODE", "lit", "lit | unlit (as dof render)", "Image"});
  for (const Flag& f : camera_flags()) flags.push_back(f);
  for (Flag f : std::vector<Flag>{
           {"f-number", "N", "2", "aperture f-number (> 0)", lens_group},
           {"focus", "M", "5", "focus distance, metres (beyond the focal length)", lens_group},
           {"samples", "K", "2048",
            "lens samples, in a progressive order (a scrambled Sobol sequence): a power of 2 "
            "is stratified over the aperture and the pixel in every box shape",
            run},
           {"threads", "N", "0", "render threads, 0 = one per hardware thread", run},
           {"cache-dir", "DIR", "", "where results are cached (default: ~/.cache/bokeh/truth)",
            run},
           {"no-cache", "", "off", "render even when a cached result exists, and do not store",
            run},
       })
    flags.push_back(f);
  for (const Flag& f : aperture_flags(lens_group)) flags.push_back(f);
  Args args(flags);
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof truth SCENE.glb --out FILE.exr [flags]",
                         "Renders the thin-lens ground truth: the scene from K points over the "
                         "aperture, each with the frustum\nsheared so the focus plane stays "
                         "fixed and a sub-pixel jitter, averaged in linear HDR. The same\nlens "
                         "flags as dof apply give the same blur (a point's disc has the thin-lens "
                         "CoC diameter).\nResults are cached by scene contents, camera, lens, "
                         "samples and size: a re-run is instant.\nThe aperture may have blades "
                         "and a ratio (Cycles' layout); the lens has no barrel, so no\ncat-eye "
                         "(optical vignetting): the layered method's --cat-eye has no truth "
                         "here.")
                   .c_str(),
               stdout);
    return 0;
  }
  const std::string scene_path =
      scene_path_of(args, leading_scene, "dof truth SCENE.glb --out FILE.exr");
  const std::string out = args.required("out");
  const OutputKind kind = output_kind(out, false);
  const std::string shading_name = args.text("shading");
  if (shading_name != "lit" && shading_name != "unlit")
    throw UsageError("--shading must be lit or unlit, not '" + shading_name + "'");
  const int samples = args.integer("samples");
  if (samples < 1 || samples > 65536) throw UsageError("--samples must be 1..65536");
  const int threads = args.integer("threads");
  if (threads < 0 || threads > 256) throw UsageError("--threads must be 0..256");
  const float f_number = args.number("f-number"), focus = args.number("focus");
  if (!(f_number > 0.0f)) throw UsageError("--f-number must be > 0");
  check_output_path(out, "out", {scene_path});
  SceneView view = load_scene_view(args, scene_path, "dof truth");
  const base::ThinLens lens{lens_focal_length_mm(args, view), f_number, focus,
                            args.number("sensor-width"), parse_aperture(args)};
  if (!(focus > lens.focal_length_mm * 1e-3f))
    throw UsageError("--focus must be beyond the focal length (" +
                     format_number(lens.focal_length_mm) + " mm)");

  engine::RenderSettings settings;
  settings.width = view.width;
  settings.height = view.height;
  settings.shading = shading_name == "lit" ? engine::Shading::Lit : engine::Shading::Unlit;
  settings.environment.exposure = std::exp2(args.number("exposure"));

  const TruthRequest request{scene_file_hash(scene_path), view.camera, settings, {lens, samples}};
  const bool use_cache = !args.has("no-cache");
  const fs::path cache_dir =
      args.has("cache-dir") ? fs::path(args.text("cache-dir")) : default_truth_cache_dir();
  const fs::path cached = truth_cache_file(cache_dir, request);
  std::error_code ec;
  // Served from the cache when the entry is whole (its checksum matches); a damaged one is
  // rendered again below, with a warning.
  if (use_cache && truth_cache_entry_intact(cached, request)) {
    if (kind == OutputKind::Ldr8)
      write_rgb(out, read_color(cached.string(), Encoding::Linear).view(), kind);
    else
      copy_atomically(cached, out);
    std::printf("wrote %s from the cache (%s)\n", out.c_str(), cached.string().c_str());
    return 0;
  }

  engine::Renderer renderer(view.scene, threads);
  const auto start = std::chrono::steady_clock::now();
  const engine::Frame frame = cached_truth(renderer, request, cache_dir, use_cache, "dof truth");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // An EXR output is the cached file itself, copied, so it is encoded once.
  if (kind == OutputKind::Ldr8)
    write_rgb(out, frame.color(), kind);
  else if (use_cache && fs::exists(cached, ec))
    copy_atomically(cached, out);
  else
    write_rgbz_exr(out, frame.color(), frame.depth_view(), false);
  const int rendered = static_cast<int>(engine::thin_lens_samples(request.lens).size());
  std::printf("%d lens samples (%.1f mm f/%s, focus %s m, aperture %s) in %.1f s; wrote %s\n",
              rendered, lens.focal_length_mm, format_number(lens.f_number).c_str(),
              format_number(lens.focus_m).c_str(), describe_aperture(lens.aperture).c_str(),
              seconds, out.c_str());
  return 0;
}

}  // namespace dofcli
