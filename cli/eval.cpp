// dof eval: every method x quality preset on the project scenes, timed on the CPU and
// scored against the thin-lens ground truth; CSV, JSON and an SVG chart of speed against
// accuracy with the Pareto front. (The first piece of issue 4's evaluation tool.)
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "image_io.h"
#include "metrics.h"
#include "postfx/dof.h"
#include "scene_view.h"

#ifndef BOKEH_SCENE_DIR
#define BOKEH_SCENE_DIR "build/assets"
#endif

namespace dofcli {
namespace {

namespace fs = std::filesystem;

// Each scene's lens, focused on its subject (as scripts/run.sh uses them).
struct SceneLens {
  const char* name;
  float focal_length_mm, f_number, focus_m;
};
constexpr std::array<SceneLens, 4> kScenes = {{
    {"teapots", 35.0f, 1.4f, 4.0f},
    {"bokeh", 80.0f, 1.8f, 2.35f},
    {"atrium", 24.0f, 1.4f, 3.0f},
    {"fence", 35.0f, 1.4f, 5.0f},
}};

struct Preset {
  std::string name;
  postfx::DofSettings settings;
};

std::vector<Preset> presets() {
  std::vector<Preset> out;
  for (const int points : {12, 24, 32, 48, 64}) {
    Preset p{"poisson" + std::to_string(points), {}};
    p.settings.method = postfx::Method::Poisson;
    p.settings.poisson_points = points;
    out.push_back(p);
  }
  {
    Preset p{"poisson32-no-halo-fix", {}};
    p.settings.method = postfx::Method::Poisson;
    p.settings.poisson_depth_aware = false;
    out.push_back(p);
  }
  for (const int taps : {7, 13, 25}) {
    Preset p{"gaussian" + std::to_string(taps), {}};
    p.settings.method = postfx::Method::Gaussian;
    p.settings.gaussian_taps = taps;
    out.push_back(p);
  }
  for (int components = 1; components <= 6; ++components) {
    Preset p{"circular" + std::to_string(components), {}};
    p.settings.method = postfx::Method::Circular;
    p.settings.circular_components = components;
    out.push_back(p);
  }
  return out;
}

struct Row {
  std::string scene, preset;
  double ms, psnr_linear, psnr_srgb, ssim, halo_psnr;
};

// Speed (x, log scale) against tone-mapped PSNR averaged over the scenes (y), each preset a
// dot, the Pareto front (no preset both faster and more accurate) as a line.
std::string svg_chart(const std::vector<std::pair<std::string, std::array<double, 2>>>& points) {
  const double w = 760, h = 440, left = 70, right = 130, top = 20, bottom = 50;
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  for (const auto& [name, p] : points) {
    x0 = std::min(x0, std::log10(p[0]));
    x1 = std::max(x1, std::log10(p[0]));
    y0 = std::min(y0, p[1]);
    y1 = std::max(y1, p[1]);
  }
  x0 -= 0.05;
  x1 += 0.05;
  y0 = std::floor(y0 - 0.5);
  y1 = std::ceil(y1 + 0.5);
  const auto sx = [&](double ms) {
    return left + (std::log10(ms) - x0) / (x1 - x0) * (w - left - right);
  };
  const auto sy = [&](double db) { return top + (y1 - db) / (y1 - y0) * (h - top - bottom); };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n";
  s << "<line x1='" << left << "' y1='" << h - bottom << "' x2='" << w - right << "' y2='"
    << h - bottom << "' stroke='black'/>\n<line x1='" << left << "' y1='" << top << "' x2='" << left
    << "' y2='" << h - bottom << "' stroke='black'/>\n";
  for (double db = y0; db <= y1; db += 1.0)
    s << "<text x='" << left - 6 << "' y='" << sy(db) + 4 << "' text-anchor='end'>" << db
      << "</text>\n";
  for (const double ms : {0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 30.0, 50.0, 100.0})
    if (std::log10(ms) >= x0 && std::log10(ms) <= x1)
      s << "<text x='" << sx(ms) << "' y='" << h - bottom + 16 << "' text-anchor='middle'>" << ms
        << "</text>\n";
  s << "<text x='" << (left + w - right) / 2 << "' y='" << h - 12
    << "' text-anchor='middle'>post-FX time per frame, ms (log)</text>\n";
  s << "<text transform='translate(16," << (top + h - bottom) / 2
    << ") rotate(-90)' text-anchor='middle'>PSNR, tone-mapped sRGB, dB (mean over scenes)</text>\n";
  std::vector<std::array<double, 2>> front;
  std::vector<std::pair<std::string, std::array<double, 2>>> sorted = points;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.second[0] < b.second[0]; });
  double best = -1e30;
  for (const auto& [name, p] : sorted)
    if (p[1] > best) {
      best = p[1];
      front.push_back(p);
    }
  s << "<polyline fill='none' stroke='#c33' stroke-width='1.5' points='";
  for (const auto& p : front) s << sx(p[0]) << "," << sy(p[1]) << " ";
  s << "'/>\n";
  for (const auto& [name, p] : points) {
    const char* colour = name.rfind("poisson", 0) == 0    ? "#1f77b4"
                         : name.rfind("gaussian", 0) == 0 ? "#2ca02c"
                                                          : "#9467bd";
    s << "<circle cx='" << sx(p[0]) << "' cy='" << sy(p[1]) << "' r='4' fill='" << colour
      << "'/>\n<text x='" << sx(p[0]) + 6 << "' y='" << sy(p[1]) - 5 << "'>" << name << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace

int run_eval(std::span<const std::string> argv) {
  Args args({
      {"scenes", "LIST", "teapots,bokeh,atrium,fence", "comma-separated project scenes"},
      {"scene-dir", "DIR", BOKEH_SCENE_DIR, "where the generated .glb scenes are"},
      {"width", "PX", "960", "image width, pixels"},
      {"height", "PX", "540", "image height, pixels"},
      {"samples", "K", "1024", "ground-truth lens samples (cached in ~/.cache/bokeh/truth)"},
      {"runs", "N", "5", "timed runs per preset; the median is reported"},
      {"threads", "N", "2", "post-FX threads"},
      {"out-dir", "DIR", "out/eval", "where eval.csv, eval.json and eval.svg go"},
  });
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(args.help("dof eval [flags]",
                         "Times every method and quality preset on the project scenes and "
                         "scores it against the thin-lens\nground truth (PSNR linear and "
                         "tone-mapped, SSIM, PSNR in the halo band); writes CSV, JSON and\nan "
                         "SVG chart of time against accuracy with the Pareto front.")
                   .c_str(),
               stdout);
    return 0;
  }
  const int width = args.integer("width"), height = args.integer("height");
  if (width < 16 || width > 8192 || height < 16 || height > 8192)
    throw UsageError("--width and --height must be 16..8192");
  const int samples = args.integer("samples"), runs = args.integer("runs");
  const int threads = args.integer("threads");
  if (samples < 1 || runs < 1 || threads < 0)
    throw UsageError("--samples, --runs >= 1, --threads >= 0");
  std::vector<std::string> wanted;
  {
    std::stringstream ss(args.text("scenes"));
    for (std::string item; std::getline(ss, item, ',');) wanted.push_back(item);
  }
  for (const std::string& name : wanted)
    if (std::none_of(kScenes.begin(), kScenes.end(),
                     [&](const SceneLens& s) { return name == s.name; }))
      throw UsageError("unknown scene '" + name + "' (teapots, bokeh, atrium, fence)");
  const fs::path out_dir = args.text("out-dir");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RuntimeError("cannot create " + out_dir.string() + ": " + ec.message());

  std::vector<Row> rows;
  const std::vector<Preset> all = presets();
  for (const std::string& scene_name : wanted) {
    const auto it = std::find_if(kScenes.begin(), kScenes.end(),
                                 [&](const SceneLens& s) { return scene_name == s.name; });
    if (it == kScenes.end()) throw UsageError("unknown scene '" + scene_name + "'");
    const std::string path = (fs::path(args.text("scene-dir")) / (scene_name + ".glb")).string();
    engine::Scene scene;
    try {
      scene = engine::load_gltf(path);
    } catch (const engine::SceneError& e) {
      throw RuntimeError(e.what());
    }
    if (!scene.camera) throw RuntimeError(path + " has no camera");
    engine::Camera camera = *scene.camera;
    const float sensor = 36.0f, aspect = static_cast<float>(width) / height;
    camera.yfov = 2.0f * std::atan(sensor / aspect / (2.0f * it->focal_length_mm));
    engine::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    engine::Renderer renderer(scene, 0);
    engine::Frame sharp, truth;
    renderer.render(camera, settings, sharp);
    std::fprintf(stderr, "dof eval: %s: ground truth, %d lens samples ...\n", scene_name.c_str(),
                 samples);
    engine::ThinLensSettings lens{it->focal_length_mm, it->f_number, it->focus_m, samples};
    engine::render_thin_lens(renderer, camera, settings, lens, truth);
    const eval::Mask everything = eval::everything(width, height);
    for (const Preset& preset : all) {
      postfx::DofSettings s = preset.settings;
      s.coc.lens = {it->focal_length_mm, it->f_number, it->focus_m, sensor};
      s.threads = threads;
      postfx::DepthOfField dof(s);
      postfx::RgbImage out(width, height);
      std::vector<double> times;
      for (int r = 0; r < runs + 1; ++r) {  // the first run warms the buffers
        postfx::PassTimes t;
        dof.apply(frame_color(sharp), frame_plane(sharp, 3), out.view(), &t);
        if (r > 0) times.push_back(t.total_ms());
      }
      std::sort(times.begin(), times.end());
      const eval::Mask halo = eval::halo_band(frame_plane(sharp, 3), dof.coc(), 8);
      Row row{scene_name,
              preset.name,
              times[times.size() / 2],
              eval::psnr_linear(out.view(), frame_color(truth), everything),
              eval::psnr_srgb(out.view(), frame_color(truth), everything),
              eval::ssim(out.view(), frame_color(truth), everything),
              halo.count() > 0 ? eval::psnr_srgb(out.view(), frame_color(truth), halo) : NAN};
      std::fprintf(stderr, "dof eval: %s %-22s %7.2f ms  PSNR %6.2f dB (sRGB %6.2f)  SSIM %.4f\n",
                   scene_name.c_str(), preset.name.c_str(), row.ms, row.psnr_linear, row.psnr_srgb,
                   row.ssim);
      rows.push_back(row);
    }
  }
  std::ofstream csv(out_dir / "eval.csv"), json(out_dir / "eval.json");
  csv << "scene,preset,ms,psnr_linear_db,psnr_srgb_db,ssim,halo_band_psnr_srgb_db\n";
  json << "{\"width\": " << width << ", \"height\": " << height << ", \"samples\": " << samples
       << ", \"threads\": " << threads << ", \"target\": \""
       << postfx::to_string(postfx::best_target()) << "\", \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    csv << r.scene << "," << r.preset << "," << r.ms << "," << r.psnr_linear << "," << r.psnr_srgb
        << "," << r.ssim << "," << r.halo_psnr << "\n";
    json << "  {\"scene\": \"" << r.scene << "\", \"preset\": \"" << r.preset
         << "\", \"ms\": " << r.ms << ", \"psnr_linear_db\": " << r.psnr_linear
         << ", \"psnr_srgb_db\": " << r.psnr_srgb << ", \"ssim\": " << r.ssim << "}"
         << (i + 1 < rows.size() ? ",\n" : "\n");
  }
  json << "]}\n";
  // The chart: each preset's mean over the scenes.
  std::map<std::string, std::array<double, 3>> sums;  // ms, psnr, count
  for (const Row& r : rows) {
    auto& a = sums[r.preset];
    a[0] += r.ms;
    a[1] += r.psnr_srgb;
    a[2] += 1;
  }
  std::vector<std::pair<std::string, std::array<double, 2>>> points;
  for (const auto& [name, a] : sums) points.push_back({name, {a[0] / a[2], a[1] / a[2]}});
  std::ofstream(out_dir / "eval.svg") << svg_chart(points);
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.second[1] > b.second[1]; });
  for (const double budget : {2.0, 5.0, 10.0}) {
    for (const auto& [name, p] : points)
      if (p[0] <= budget) {
        std::printf("best under %g ms at %dx%d: %s (%.2f ms, PSNR sRGB %.2f dB)\n", budget, width,
                    height, name.c_str(), p[0], p[1]);
        break;
      }
  }
  std::printf("wrote %s, %s and %s\n", (out_dir / "eval.csv").string().c_str(),
              (out_dir / "eval.json").string().c_str(), (out_dir / "eval.svg").string().c_str());
  return 0;
}

}  // namespace dofcli
