// dof truth: the thin-lens ground truth of a glTF scene (engine/thin_lens.h), with the
// camera and lens flags of dof render and dof apply, cached by scene, camera, lens and size.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>  // isatty

#include "args.h"
#include "commands.h"
#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "image_io.h"
#include "scene_view.h"

namespace dofcli {
namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull) {
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path default_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "bokeh" / "truth";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "bokeh" / "truth";
  return fs::temp_directory_path() / "bokeh-truth";
}

// Copies through a temporary name next to `to`, so a reader never sees half a file.
void copy_atomically(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  // Appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string here.
  std::string name(1, '.');
  name.append(to.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  const fs::path tmp = to.parent_path() / name;
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::rename(tmp, to, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeError("cannot write '" + to.string() + "': " + ec.message());
  }
}

}  // namespace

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
           {"samples", "K", "1024",
            "lens samples, stratified over the aperture (rounded up to a square); at 256 "
            "small far highlights still show grain",
            run},
           {"threads", "N", "0", "render threads, 0 = one per hardware thread", run},
           {"cache-dir", "DIR", "", "where results are cached (default: ~/.cache/bokeh/truth)",
            run},
           {"no-cache", "", "off", "render even when a cached result exists, and do not store",
            run},
       })
    flags.push_back(f);
  Args args(flags);
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof truth SCENE.glb --out FILE.exr [flags]",
                         "Renders the thin-lens ground truth: the scene from K points over the "
                         "aperture, each with the frustum\nsheared so the focus plane stays "
                         "fixed and a sub-pixel jitter, averaged in linear HDR. The same\nlens "
                         "flags as dof apply give the same blur (a point's disc has the thin-lens "
                         "CoC diameter).\nResults are cached by scene contents, camera, lens, "
                         "samples and size: a re-run is instant.")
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
  engine::ThinLensSettings lens;
  lens.focal_length_mm = lens_focal_length_mm(args, view);
  lens.f_number = f_number;
  lens.focus_m = focus;
  lens.samples = samples;
  if (!(focus > lens.focal_length_mm * 1e-3f))
    throw UsageError("--focus must be beyond the focal length (" +
                     format_number(lens.focal_length_mm) + " mm)");

  engine::RenderSettings settings;
  settings.width = view.width;
  settings.height = view.height;
  settings.shading = shading_name == "lit" ? engine::Shading::Lit : engine::Shading::Unlit;
  settings.environment.exposure = std::exp2(args.number("exposure"));

  // The cache key: the scene's bytes and every setting that changes a pixel.
  const engine::Camera& c = view.camera;
  std::ostringstream key;
  key.precision(9);
  key << "truth-v1 " << view.width << "x" << view.height << " " << shading_name << " "
      << settings.environment.exposure << " " << c.position.x << "," << c.position.y << ","
      << c.position.z << " " << c.forward.x << "," << c.forward.y << "," << c.forward.z << " "
      << c.up.x << "," << c.up.y << "," << c.up.z << " " << c.yfov << " " << c.znear << " "
      << c.zfar << " " << lens.focal_length_mm << " " << lens.f_number << " " << lens.focus_m << " "
      << lens.samples;
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.exr",
                static_cast<unsigned long long>(fnv1a(key.str(), fnv1a(read_file(scene_path)))));
  const bool use_cache = !args.has("no-cache");
  const fs::path cache_dir =
      args.has("cache-dir") ? fs::path(args.text("cache-dir")) : default_cache_dir();
  const fs::path cached = cache_dir / name;
  std::error_code ec;
  if (use_cache && fs::exists(cached, ec)) {
    if (kind == OutputKind::Ldr8)
      write_rgb(out, read_color(cached.string(), Encoding::Linear).view(), kind);
    else
      copy_atomically(cached, out);
    std::printf("wrote %s from the cache (%s)\n", out.c_str(), cached.string().c_str());
    return 0;
  }

  engine::Renderer renderer(view.scene, threads);
  engine::Frame frame;
  const bool tty = ::isatty(2) != 0;
  const auto start = std::chrono::steady_clock::now();
  int last_decile = -1, rendered = 0;
  engine::render_thin_lens(renderer, view.camera, settings, lens, frame, [&](int done, int total) {
    const int decile = done * 10 / total;
    if (tty) {
      std::fprintf(stderr, "\rdof truth: sample %d/%d", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (decile != last_decile) {
      std::fprintf(stderr, "dof truth: %d%% (%d/%d samples)\n", decile * 10, done, total);
    }
    last_decile = decile;
    rendered = total;
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const postfx::ConstRgbView rgb = frame_color(frame);
  if (kind == OutputKind::Ldr8)
    write_rgb(out, rgb, kind);
  else
    write_rgbz_exr(out, rgb, frame_plane(frame, 3), false);
  if (use_cache) {
    // The cache holds the EXR; an EXR output is encoded once and copied there.
    try {
      fs::create_directories(cache_dir);
      if (kind == OutputKind::Ldr8)
        write_rgbz_exr(cached.string(), rgb, frame_plane(frame, 3), false);
      else
        copy_atomically(out, cached);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dof truth: warning: not cached: %s\n", e.what());
    }
  }
  std::printf("%d lens samples (%.1f mm f/%s, focus %s m) in %.1f s; wrote %s\n", rendered,
              lens.focal_length_mm, format_number(lens.f_number).c_str(),
              format_number(lens.focus_m).c_str(), seconds, out.c_str());
  return 0;
}

}  // namespace dofcli
