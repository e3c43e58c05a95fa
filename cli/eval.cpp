// dof eval: every method x quality preset on the project scenes, timed on the CPU and scored
// against the thin-lens ground truth, over the whole image and where the seed's methods fail
// (halo band, near-edge band, bokeh shape, temporal flicker); writes CSV, JSON, PSNR and SSIM
// charts (SVG and PNG) with the Pareto front, a gallery with error heat maps and crops, and a
// Markdown report with the seed's tables B.1-B.3 redone for our passes.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "args.h"
#include "chart.h"
#include "commands.h"
#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "image_io.h"
#include "metrics.h"
#include "postfx/dof.h"
#include "scene_view.h"
#include "truth_cache.h"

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
constexpr float kSensorMm = 36.0f;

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

// The presets shown side by side in the gallery's crops: one or two of each method.
const std::vector<std::string> kCropPresets = {
    "poisson32", "poisson32-no-halo-fix", "gaussian13", "circular1", "circular2", "circular6"};

struct Row {
  std::string scene, preset, method;
  postfx::PassTimes passes;  // the median of each pass
  double ms = 0;             // the median total
  std::size_t working_bytes = 0;
  double psnr_linear = NAN, psnr_srgb = NAN, ssim = NAN, halo_psnr = NAN, near_psnr = NAN;
  double halo_psnr_linear = NAN, halo_ssim = NAN, near_psnr_linear = NAN, near_ssim = NAN;
  double bokeh_iou = NAN, bokeh_asymmetry = NAN, bokeh_ripple = NAN, bokeh_edge = NAN;
  double flicker = NAN;
  double psnr_srgb_2k = NAN;  // against the truth with twice the samples (--convergence)
};

std::string num(double v, int precision = 4) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(precision);
  s << std::fixed << v;
  return s.str();
}
std::string json_num(double v) {
  return std::isfinite(v) ? num(v, 6) : "null";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// |error| of the tone-mapped images, the largest over R, G, B, mapped 0 .. 0.25 onto black,
// blue, red, yellow, white (as display colours; decoded so write_rgb's sRGB gives them back).
postfx::RgbImage error_heat_map(const postfx::ConstRgbView& test,
                                const postfx::ConstRgbView& truth) {
  postfx::RgbImage map(truth.width(), truth.height());
  constexpr std::array<std::array<float, 3>, 5> kRamp = {
      {{0, 0, 0}, {0.1f, 0.2f, 0.9f}, {0.9f, 0.1f, 0.1f}, {1.0f, 0.9f, 0.1f}, {1, 1, 1}}};
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      float e = 0;
      for (int c = 0; c < 3; ++c)
        e = std::max(e, std::abs(linear_to_srgb(std::clamp(test.c[c].at(x, y), 0.0f, 1.0f)) -
                                 linear_to_srgb(std::clamp(truth.c[c].at(x, y), 0.0f, 1.0f))));
      const float t = std::clamp(e / 0.25f, 0.0f, 1.0f) * 4.0f;
      const int i = std::min(3, static_cast<int>(t));
      const float f = t - static_cast<float>(i);
      for (int c = 0; c < 3; ++c)
        map.c[c].at(x, y) = srgb_to_linear(kRamp[i][c] + f * (kRamp[i + 1][c] - kRamp[i][c]));
    }
  return map;
}

// A square crop, scaled up by `zoom` (nearest), clamped at the image's edges.
struct Crop {
  int x0 = 0, y0 = 0, size = 0;
};
postfx::RgbImage crop(const postfx::ConstRgbView& img, const Crop& c, int zoom) {
  postfx::RgbImage out(c.size * zoom, c.size * zoom);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x)
      for (int ch = 0; ch < 3; ++ch)
        out.c[ch].at(x, y) = img.c[ch].at(std::clamp(c.x0 + x / zoom, 0, img.width() - 1),
                                          std::clamp(c.y0 + y / zoom, 0, img.height() - 1));
  return out;
}
// Side by side, a 4-pixel white gap between.
postfx::RgbImage strip(const std::vector<postfx::RgbImage>& parts) {
  int w = 0, h = 0;
  for (const auto& p : parts) {
    w += p.width() + 4;
    h = std::max(h, p.height());
  }
  postfx::RgbImage out(std::max(w - 4, 1), std::max(h, 1));
  for (auto& plane : out.c)
    for (int y = 0; y < out.height(); ++y)
      for (int x = 0; x < out.width(); ++x) plane.at(x, y) = 1.0f;
  int x0 = 0;
  for (const auto& p : parts) {
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x) out.c[ch].at(x0 + x, y) = p.c[ch].at(x, y);
    x0 += p.width() + 4;
  }
  return out;
}
// The crop of `size` pixels holding the most of the region (searched on a coarse grid).
Crop densest(const eval::Mask& m, int size) {
  Crop best{0, 0, size};
  std::size_t best_count = 0;
  const int step = std::max(4, size / 4);
  for (int y0 = 0; y0 + size <= m.height; y0 += step)
    for (int x0 = 0; x0 + size <= m.width; x0 += step) {
      std::size_t n = 0;
      for (int y = y0; y < y0 + size; y += 2)
        for (int x = x0; x < x0 + size; x += 2) n += m.at(x, y);
      if (n > best_count) {
        best_count = n;
        best = {x0, y0, size};
      }
    }
  return best_count > 0 ? best : Crop{};
}

struct SceneImages {
  std::string name;
  std::vector<std::pair<std::string, std::string>> crops;  // what, file
  bool has_bokeh = false;
  std::size_t highlights = 0, halo_pixels = 0, near_pixels = 0;
  double truth_k_vs_2k_psnr = NAN, max_convergence_delta = NAN;
};

void write_report(const fs::path& dir, const std::vector<Row>& rows,
                  const std::vector<SceneImages>& scenes, const std::string& header, bool gallery,
                  bool convergence, const std::vector<std::string>& bests) {
  std::ofstream md(dir / "report.md");
  md << "# dof eval report\n\n" << header << "\n\n";
  md << "![time against PSNR](chart_psnr.png)\n\n![time against SSIM](chart_ssim.png)\n\n";
  for (const std::string& b : bests) md << "- " << b << "\n";
  // Means over the scenes, per preset, in preset order.
  std::vector<std::string> order;
  for (const Row& r : rows)
    if (std::find(order.begin(), order.end(), r.preset) == order.end()) order.push_back(r.preset);
  const auto mean_of = [&](const std::string& preset, auto field) {
    double s = 0;
    int n = 0;
    for (const Row& r : rows)
      if (r.preset == preset && !std::isnan(field(r))) {
        s += field(r);
        ++n;
      }
    return n ? s / n : NAN;
  };
  md << "\n## Accuracy and failure modes (mean over scenes)\n\n"
        "| preset | ms | PSNR lin dB | PSNR sRGB dB | SSIM | halo band dB | near-edge band dB | "
        "bokeh IoU | bokeh asymmetry | bokeh ripple | bokeh edge error | flicker (1/255) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& p : order)
    md << "| " << p << " | " << num(mean_of(p, [](const Row& r) { return r.ms; }), 2) << " | "
       << num(mean_of(p, [](const Row& r) { return r.psnr_linear; }), 2) << " | "
       << num(mean_of(p, [](const Row& r) { return r.psnr_srgb; }), 2) << " | "
       << num(mean_of(p, [](const Row& r) { return r.ssim; }), 4) << " | "
       << num(mean_of(p, [](const Row& r) { return r.halo_psnr; }), 2) << " | "
       << num(mean_of(p, [](const Row& r) { return r.near_psnr; }), 2) << " | "
       << num(mean_of(p, [](const Row& r) { return r.bokeh_iou; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.bokeh_asymmetry; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.bokeh_ripple; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.bokeh_edge; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.flicker; }), 2) << " |\n";
  md << "\nHalo band: background next to in-focus silhouettes. Near-edge band: in-focus pixels "
        "that blurry foreground should cover. Bokeh: isolated highlights against the ideal disc "
        "(IoU 1, asymmetry 0, ripple 0 are ideal; edge error against the truth's radial "
        "profile). Flicker: frame-to-frame change minus the truth's, camera panning a quarter "
        "pixel a frame over anti-aliased input. eval.csv and eval.json also hold each band's "
        "linear PSNR and SSIM.\n";
  md << "\n## B.1: time per pass, ms (mean over scenes)\n\n"
        "| preset | CoC | downsample | blur x | blur y | composite |\n|---|---|---|---|---|---|\n";
  for (const std::string& p : order)
    md << "| " << p << " | " << num(mean_of(p, [](const Row& r) { return r.passes.coc_ms; }), 3)
       << " | " << num(mean_of(p, [](const Row& r) { return r.passes.downsample_ms; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.passes.blur_x_ms; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.passes.blur_y_ms; }), 3) << " | "
       << num(mean_of(p, [](const Row& r) { return r.passes.composite_ms; }), 3) << " |\n";
  md << "\n## B.2: total time per method, ms\n\n| preset |";
  for (const SceneImages& s : scenes) md << " " << s.name << " |";
  md << " mean |\n|---|";
  for (std::size_t i = 0; i <= scenes.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& p : order) {
    md << "| " << p << " |";
    for (const SceneImages& s : scenes)
      for (const Row& r : rows)
        if (r.preset == p && r.scene == s.name) md << " " << num(r.ms, 2) << " |";
    md << " " << num(mean_of(p, [](const Row& r) { return r.ms; }), 2) << " |\n";
  }
  md << "\n## B.3: memory per method\n\nThe buffers each method allocates (full-res CoC, "
        "quarter-res colour and CoC, the blur's intermediates), from "
        "`DepthOfField::working_bytes()`.\n\n| preset | MiB |\n|---|---|\n";
  for (const std::string& p : order)
    md << "| " << p << " | "
       << num(mean_of(p, [](const Row& r) { return static_cast<double>(r.working_bytes); }) /
                  (1024.0 * 1024.0),
              2)
       << " |\n";
  if (convergence) {
    md << "\n## Convergence of the ground truth\n\nEach preset scored against the truth with K "
          "and with 2K lens samples; the largest change of its sRGB PSNR.\n\n"
          "| scene | truth K vs 2K, PSNR sRGB dB | largest change of a preset's PSNR, dB |\n"
          "|---|---|---|\n";
    for (const SceneImages& s : scenes)
      md << "| " << s.name << " | " << num(s.truth_k_vs_2k_psnr, 2) << " | "
         << num(s.max_convergence_delta, 3) << " |\n";
  }
  if (gallery) {
    md << "\n## Gallery\n\nEach scene's ground truth, sharp frame, every preset and its error "
          "heat map (|error| of the tone-mapped image, 0 black, 0.25 and above white) are in "
          "`gallery/SCENE/`. Crops, left to right: truth, then";
    for (const std::string& p : kCropPresets) md << " " << p;
    md << ".\n";
    for (const SceneImages& s : scenes) {
      md << "\n### " << s.name << "\n\n![truth](gallery/" << s.name << "/truth.png)\n";
      for (const auto& [what, file] : s.crops)
        md << "\n" << what << ":\n\n![" << what << "](" << file << ")\n";
    }
  }
}

}  // namespace

int run_eval(std::span<const std::string> argv) {
  Args args({
      {"scenes", "LIST", "teapots,bokeh,atrium,fence", "comma-separated project scenes"},
      {"scene-dir", "DIR", BOKEH_SCENE_DIR, "where the generated .glb scenes are"},
      {"width", "PX", "960", "image width, pixels"},
      {"height", "PX", "540", "image height, pixels"},
      {"samples", "K", "2048", "ground-truth lens samples"},
      {"convergence", "", "off", "also render the truth with 2K samples and report the change"},
      {"temporal-frames", "N", "5",
       "frames of a quarter-pixel camera pan for the flicker metric (0: skip it)"},
      {"temporal-samples", "K", "256", "lens samples of each flicker frame's truth"},
      {"max-coc", "PX", "auto",
       "CoC diameter clamp of every method; auto: the lens's CoC at infinity, so no far blur is "
       "clamped (the truth has no clamp)"},
      {"runs", "N", "5", "timed runs per preset; the median is reported"},
      {"threads", "N", "2", "post-FX threads"},
      {"no-gallery", "", "off", "skip the gallery images and crops"},
      {"out-dir", "DIR", "out/eval", "where the report, CSV, JSON, charts and gallery go"},
      {"cache-dir", "DIR", "", "ground-truth cache (default: ~/.cache/bokeh/truth)"},
      {"no-cache", "", "off", "render every truth, and store none"},
  });
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(
        args.help("dof eval [flags]",
                  "Times every method and quality preset on the project scenes and scores it "
                  "against the thin-lens\nground truth: PSNR (linear, tone-mapped), SSIM, and "
                  "the seed's failure modes: the halo band, the\nnear-edge band, bokeh shape "
                  "(IoU with the ideal disc, asymmetry, ripple, edge profile) and flicker\n"
                  "under a sub-pixel camera pan. Writes report.md (tables B.1-B.3, best preset "
                  "per time budget),\neval.csv, eval.json, chart_psnr and chart_ssim (.svg, "
                  ".png) with the Pareto front, and a gallery\nwith error heat maps and crops. "
                  "Ground truths are cached, so a re-run only re-times and re-scores.")
            .c_str(),
        stdout);
    return 0;
  }
  const int width = args.integer("width"), height = args.integer("height");
  if (width < 16 || width > 8192 || height < 16 || height > 8192)
    throw UsageError("--width and --height must be 16..8192");
  const int samples = args.integer("samples"), runs = args.integer("runs");
  const int threads = args.integer("threads"), temporal_frames = args.integer("temporal-frames");
  const int temporal_samples = args.integer("temporal-samples");
  if (samples < 1 || samples > 65536 || runs < 1 || threads < 0 || temporal_frames < 0 ||
      temporal_frames == 1 || temporal_samples < 1)
    throw UsageError(
        "--samples 1..65536, --runs >= 1, --threads >= 0, --temporal-frames 0 or >= 2, "
        "--temporal-samples >= 1");
  const bool auto_max_coc = args.text("max-coc") == "auto";
  const float max_coc = auto_max_coc ? 0.0f : args.number("max-coc");
  if (!auto_max_coc && !(max_coc >= 1.0f && max_coc <= 256.0f))
    throw UsageError("--max-coc must be auto or 1..256");
  const bool convergence = args.has("convergence"), gallery = !args.has("no-gallery");
  const bool use_cache = !args.has("no-cache");
  const fs::path cache_dir =
      args.has("cache-dir") ? fs::path(args.text("cache-dir")) : default_truth_cache_dir();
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
  std::vector<SceneImages> scene_images;
  const std::vector<Preset> all = presets();
  for (std::size_t si = 0; si < wanted.size(); ++si) {
    const std::string& scene_name = wanted[si];
    const SceneLens& lens = *std::find_if(kScenes.begin(), kScenes.end(),
                                          [&](const SceneLens& s) { return scene_name == s.name; });
    const std::string path = (fs::path(args.text("scene-dir")) / (scene_name + ".glb")).string();
    engine::Scene scene;
    try {
      scene = engine::load_gltf(path);
    } catch (const engine::SceneError& e) {
      throw RuntimeError(e.what());
    }
    if (!scene.camera) throw RuntimeError(path + " has no camera");
    engine::Camera camera = *scene.camera;
    const float aspect = static_cast<float>(width) / height;
    camera.yfov = 2.0f * std::atan(kSensorMm / aspect / (2.0f * lens.focal_length_mm));
    engine::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    const std::uint64_t scene_hash = scene_file_hash(path);
    engine::Renderer renderer(scene, 0);
    engine::Frame sharp;
    renderer.render(camera, settings, sharp);
    const std::string label = "dof eval: " + scene_name + " [" + std::to_string(si + 1) + "/" +
                              std::to_string(wanted.size()) + "]";
    const engine::ThinLensSettings thin_lens{lens.focal_length_mm, lens.f_number, lens.focus_m,
                                             samples};
    const engine::Frame truth = cached_truth(renderer, {scene_hash, camera, settings, thin_lens},
                                             cache_dir, use_cache, label + " truth");
    SceneImages images;
    images.name = scene_name;
    engine::Frame truth_2k;
    if (convergence) {
      engine::ThinLensSettings twice = thin_lens;
      twice.samples = 2 * samples;
      truth_2k = cached_truth(renderer, {scene_hash, camera, settings, twice}, cache_dir, use_cache,
                              label + " truth, 2K samples");
      images.truth_k_vs_2k_psnr = eval::psnr_srgb(frame_color(truth), frame_color(truth_2k),
                                                  eval::everything(width, height));
    }
    // The flicker frames: the camera pans sideways a quarter pixel (at the focus distance) a
    // frame. The methods get anti-aliased input (16 jittered pinhole renders), or the
    // renderer's stair-stepping would swamp their own shimmer.
    std::vector<engine::Frame> pan_input, pan_truth;
    const glm::vec3 right = glm::normalize(glm::cross(camera.forward, camera.up));
    const float step_m = 0.25f * 2.0f * lens.focus_m * std::tan(0.5f * camera.yfov) / height;
    for (int t = 0; t < temporal_frames; ++t) {
      engine::Camera moved = camera;
      moved.position += right * (step_m * static_cast<float>(t));
      const std::string frame_label =
          label + " pan frame " + std::to_string(t + 1) + "/" + std::to_string(temporal_frames);
      pan_input.push_back(cached_truth(
          renderer, {scene_hash, moved, settings, {lens.focal_length_mm, 1e6f, lens.focus_m, 16}},
          cache_dir, use_cache, frame_label + " input"));
      pan_truth.push_back(
          cached_truth(renderer,
                       {scene_hash,
                        moved,
                        settings,
                        {lens.focal_length_mm, lens.f_number, lens.focus_m, temporal_samples}},
                       cache_dir, use_cache, frame_label + " truth"));
    }
    std::vector<postfx::ConstRgbView> pan_truth_views;
    for (const engine::Frame& f : pan_truth) pan_truth_views.push_back(frame_color(f));

    const eval::Mask everything = eval::everything(width, height);
    eval::Mask halo, near;
    std::vector<eval::Highlight> lights;
    std::vector<std::vector<double>> truth_profiles;
    const fs::path gallery_dir = out_dir / "gallery" / scene_name;
    if (gallery) {
      fs::create_directories(gallery_dir, ec);
      if (ec) throw RuntimeError("cannot create " + gallery_dir.string() + ": " + ec.message());
      write_rgb((gallery_dir / "truth.png").string(), frame_color(truth), OutputKind::Ldr8);
      write_rgb((gallery_dir / "sharp.png").string(), frame_color(sharp), OutputKind::Ldr8);
    }
    std::map<std::string, postfx::RgbImage> crop_sources;
    double max_delta = 0;
    for (std::size_t pi = 0; pi < all.size(); ++pi) {
      const Preset& preset = all[pi];
      postfx::DofSettings s = preset.settings;
      s.coc.lens = {lens.focal_length_mm, lens.f_number, lens.focus_m, kSensorMm};
      s.coc.max_coc_px =
          auto_max_coc
              ? std::clamp(std::ceil(postfx::thin_lens_scale_px(s.coc.lens, width)), 1.0f, 256.0f)
              : max_coc;
      s.threads = threads;
      postfx::DepthOfField dof(s);
      postfx::RgbImage out(width, height);
      std::array<std::vector<double>, 6> t;  // per pass, then the total
      for (int r = 0; r < runs + 1; ++r) {   // the first run warms the buffers
        postfx::PassTimes pt;
        dof.apply(frame_color(sharp), frame_plane(sharp, 3), out.view(), &pt);
        if (r == 0) continue;
        t[0].push_back(pt.coc_ms);
        t[1].push_back(pt.downsample_ms);
        t[2].push_back(pt.blur_x_ms);
        t[3].push_back(pt.blur_y_ms);
        t[4].push_back(pt.composite_ms);
        t[5].push_back(pt.total_ms());
      }
      if (pi == 0) {  // the CoC, and so the regions, are the same for every preset
        halo = eval::halo_band(frame_plane(sharp, 3), dof.coc(), 8);
        near = eval::near_edge_band(frame_plane(sharp, 3), dof.coc());
        lights = eval::find_highlights(frame_color(sharp), dof.coc());
        for (const eval::Highlight& h : lights)
          truth_profiles.push_back(eval::radial_profile(frame_color(truth), h));
        images.highlights = lights.size();
        images.halo_pixels = halo.count();
        images.near_pixels = near.count();
      }
      Row row;
      row.scene = scene_name;
      row.preset = preset.name;
      row.method = postfx::to_string(s.method);
      row.passes = {median(t[0]), median(t[1]), median(t[2]), median(t[3]), median(t[4])};
      row.ms = median(t[5]);
      row.working_bytes = dof.working_bytes();
      row.psnr_linear = eval::psnr_linear(out.view(), frame_color(truth), everything);
      row.psnr_srgb = eval::psnr_srgb(out.view(), frame_color(truth), everything);
      row.ssim = eval::ssim(out.view(), frame_color(truth), everything);
      if (halo.count() > 0) {
        row.halo_psnr = eval::psnr_srgb(out.view(), frame_color(truth), halo);
        row.halo_psnr_linear = eval::psnr_linear(out.view(), frame_color(truth), halo);
        row.halo_ssim = eval::ssim(out.view(), frame_color(truth), halo);
      }
      if (near.count() > 0) {
        row.near_psnr = eval::psnr_srgb(out.view(), frame_color(truth), near);
        row.near_psnr_linear = eval::psnr_linear(out.view(), frame_color(truth), near);
        row.near_ssim = eval::ssim(out.view(), frame_color(truth), near);
      }
      if (!lights.empty()) {
        std::array<double, 4> sum{};
        for (std::size_t i = 0; i < lights.size(); ++i) {
          const eval::BokehShape b = eval::bokeh_shape(out.view(), lights[i], truth_profiles[i]);
          sum[0] += b.iou;
          sum[1] += b.asymmetry;
          sum[2] += b.ripple;
          sum[3] += b.edge_error;
        }
        const double n = static_cast<double>(lights.size());
        row.bokeh_iou = sum[0] / n;
        row.bokeh_asymmetry = sum[1] / n;
        row.bokeh_ripple = sum[2] / n;
        row.bokeh_edge = sum[3] / n;
      }
      if (temporal_frames >= 2) {
        std::vector<postfx::RgbImage> outs;
        std::vector<postfx::ConstRgbView> views;
        for (const engine::Frame& f : pan_input) {
          outs.emplace_back(width, height);
          dof.apply(frame_color(f), frame_plane(f, 3), outs.back().view());
        }
        for (const auto& o : outs) views.push_back(o.view());
        row.flicker = eval::flicker(views, pan_truth_views);
      }
      if (convergence) {
        row.psnr_srgb_2k = eval::psnr_srgb(out.view(), frame_color(truth_2k), everything);
        max_delta = std::max(max_delta, std::abs(row.psnr_srgb_2k - row.psnr_srgb));
      }
      if (gallery) {
        write_rgb((gallery_dir / (preset.name + ".png")).string(), out.view(), OutputKind::Ldr8);
        write_rgb((gallery_dir / (preset.name + "_error.png")).string(),
                  error_heat_map(out.view(), frame_color(truth)).view(), OutputKind::Ldr8);
        if (std::find(kCropPresets.begin(), kCropPresets.end(), preset.name) != kCropPresets.end())
          crop_sources.emplace(preset.name, std::move(out));  // out is not used after this
      }
      std::fprintf(stderr,
                   "%s: %-22s %7.2f ms  PSNR %6.2f dB (sRGB %6.2f)  SSIM %.4f  halo %s  near %s  "
                   "bokeh IoU %s  flicker %s\n",
                   label.c_str(), preset.name.c_str(), row.ms, row.psnr_linear, row.psnr_srgb,
                   row.ssim, num(row.halo_psnr, 2).c_str(), num(row.near_psnr, 2).c_str(),
                   num(row.bokeh_iou, 3).c_str(), num(row.flicker, 2).c_str());
      rows.push_back(row);
    }
    if (convergence) images.max_convergence_delta = max_delta;
    if (gallery) {
      const auto add_crop = [&](const std::string& what, const std::string& file, Crop c) {
        if (c.size <= 0) return;
        const int zoom = std::max(1, 160 / c.size);
        std::vector<postfx::RgbImage> parts;
        parts.push_back(crop(frame_color(truth), c, zoom));
        for (const std::string& p : kCropPresets)
          if (crop_sources.count(p)) parts.push_back(crop(crop_sources.at(p).view(), c, zoom));
        write_rgb((gallery_dir / file).string(), strip(parts).view(), OutputKind::Ldr8);
        images.crops.push_back({what, "gallery/" + scene_name + "/" + file});
      };
      const int size = std::max(16, std::min(width, height) / 6);
      add_crop("halo band", "crop_halo.png", densest(halo, size));
      add_crop("near edge", "crop_near.png", densest(near, size));
      if (!lights.empty()) {
        const eval::Highlight& h = lights[lights.size() / 2];
        const int s = std::max(16, static_cast<int>(std::ceil(1.6f * h.diameter_px)));
        add_crop("bokeh", "crop_bokeh.png",
                 {static_cast<int>(h.x) - s / 2, static_cast<int>(h.y) - s / 2, s});
      }
    }
    scene_images.push_back(images);
  }

  // Per preset, the means over the scenes: the charts and the best under each budget.
  std::map<std::string, std::array<double, 4>> sums;  // ms, psnr, ssim, count
  for (const Row& r : rows) {
    auto& a = sums[r.preset];
    a[0] += r.ms;
    a[1] += r.psnr_srgb;
    a[2] += r.ssim;
    a[3] += 1;
  }
  std::vector<eval::ChartPoint> psnr_points, ssim_points;
  for (const auto& [name, a] : sums) {
    psnr_points.push_back({name, a[0] / a[3], a[1] / a[3]});
    ssim_points.push_back({name, a[0] / a[3], a[2] / a[3]});
  }
  const eval::ChartSpec psnr_spec{"PSNR, tone-mapped sRGB, dB (mean over scenes)", 1.0};
  const eval::ChartSpec ssim_spec{"SSIM (mean over scenes)", 0.01};
  std::ofstream(out_dir / "chart_psnr.svg") << eval::chart_svg(psnr_points, psnr_spec);
  std::ofstream(out_dir / "chart_ssim.svg") << eval::chart_svg(ssim_points, ssim_spec);
  for (const auto& [file, points, spec] : {std::tuple{"chart_psnr.png", psnr_points, psnr_spec},
                                           std::tuple{"chart_ssim.png", ssim_points, ssim_spec}}) {
    const std::string why = eval::write_chart_png((out_dir / file).string(), points, spec);
    if (!why.empty()) std::fprintf(stderr, "dof eval: warning: %s: %s\n", file, why.c_str());
  }
  std::vector<eval::ChartPoint> by_accuracy = psnr_points;
  std::sort(by_accuracy.begin(), by_accuracy.end(),
            [](const auto& a, const auto& b) { return a.value > b.value; });
  std::vector<std::string> bests;
  for (const double budget : {2.0, 5.0, 10.0}) {
    for (const eval::ChartPoint& p : by_accuracy)
      if (p.ms <= budget) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "best under %g ms at %dx%d: %s (%.2f ms, PSNR sRGB %.2f dB)", budget, width,
                      height, p.label.c_str(), p.ms, p.value);
        bests.push_back(line);
        break;
      }
  }

  std::ofstream csv(out_dir / "eval.csv"), json(out_dir / "eval.json");
  csv << "scene,preset,method,ms,coc_ms,downsample_ms,blur_x_ms,blur_y_ms,composite_ms,"
         "working_bytes,psnr_linear_db,psnr_srgb_db,ssim,halo_band_psnr_srgb_db,"
         "halo_band_psnr_linear_db,halo_band_ssim,near_edge_band_psnr_srgb_db,"
         "near_edge_band_psnr_linear_db,near_edge_band_ssim,bokeh_iou,bokeh_asymmetry,bokeh_ripple,"
         "bokeh_edge_error,"
         "flicker_255,psnr_srgb_2k_db\n";
  const std::string target = postfx::to_string(postfx::best_target());
  json << "{\"width\": " << width << ", \"height\": " << height << ", \"samples\": " << samples
       << ", \"temporal_frames\": " << temporal_frames << ", \"threads\": " << threads
       << ", \"target\": \"" << target << "\", \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    csv << r.scene << "," << r.preset << "," << r.method << "," << num(r.ms) << ","
        << num(r.passes.coc_ms) << "," << num(r.passes.downsample_ms) << ","
        << num(r.passes.blur_x_ms) << "," << num(r.passes.blur_y_ms) << ","
        << num(r.passes.composite_ms) << "," << r.working_bytes << "," << num(r.psnr_linear) << ","
        << num(r.psnr_srgb) << "," << num(r.ssim) << "," << num(r.halo_psnr) << ","
        << num(r.halo_psnr_linear) << "," << num(r.halo_ssim) << "," << num(r.near_psnr) << ","
        << num(r.near_psnr_linear) << "," << num(r.near_ssim) << "," << num(r.bokeh_iou) << ","
        << num(r.bokeh_asymmetry) << "," << num(r.bokeh_ripple) << "," << num(r.bokeh_edge) << ","
        << num(r.flicker) << "," << num(r.psnr_srgb_2k) << "\n";
    json << "  {\"scene\": \"" << r.scene << "\", \"preset\": \"" << r.preset
         << "\", \"method\": \"" << r.method << "\", \"ms\": " << json_num(r.ms)
         << ", \"passes_ms\": {\"coc\": " << json_num(r.passes.coc_ms)
         << ", \"downsample\": " << json_num(r.passes.downsample_ms)
         << ", \"blur_x\": " << json_num(r.passes.blur_x_ms)
         << ", \"blur_y\": " << json_num(r.passes.blur_y_ms)
         << ", \"composite\": " << json_num(r.passes.composite_ms)
         << "}, \"working_bytes\": " << r.working_bytes
         << ", \"psnr_linear_db\": " << json_num(r.psnr_linear)
         << ", \"psnr_srgb_db\": " << json_num(r.psnr_srgb) << ", \"ssim\": " << json_num(r.ssim)
         << ", \"halo_band_psnr_srgb_db\": " << json_num(r.halo_psnr)
         << ", \"halo_band_psnr_linear_db\": " << json_num(r.halo_psnr_linear)
         << ", \"halo_band_ssim\": " << json_num(r.halo_ssim)
         << ", \"near_edge_band_psnr_srgb_db\": " << json_num(r.near_psnr)
         << ", \"near_edge_band_psnr_linear_db\": " << json_num(r.near_psnr_linear)
         << ", \"near_edge_band_ssim\": " << json_num(r.near_ssim)
         << ", \"bokeh\": {\"iou\": " << json_num(r.bokeh_iou)
         << ", \"asymmetry\": " << json_num(r.bokeh_asymmetry)
         << ", \"ripple\": " << json_num(r.bokeh_ripple)
         << ", \"edge_error\": " << json_num(r.bokeh_edge)
         << "}, \"flicker_255\": " << json_num(r.flicker)
         << ", \"psnr_srgb_2k_db\": " << json_num(r.psnr_srgb_2k) << "}"
         << (i + 1 < rows.size() ? ",\n" : "\n");
  }
  json << "]}\n";
  std::ostringstream header;
  header << width << "x" << height << ", ground truth " << samples << " lens samples, CoC clamp "
         << (auto_max_coc ? std::string("at the lens's CoC at infinity") : num(max_coc, 1) + " px")
         << ", post-FX " << threads << " threads, SIMD target " << target << ", median of " << runs
         << " timed runs; flicker over " << temporal_frames << " frames (truth " << temporal_samples
         << " samples each).";
  std::string scene_list;
  for (const SceneImages& s : scene_images)
    scene_list += "\n- " + s.name + ": " + std::to_string(s.halo_pixels) + " halo-band, " +
                  std::to_string(s.near_pixels) + " near-edge-band pixels, " +
                  std::to_string(s.highlights) + " isolated highlights";
  write_report(out_dir, rows, scene_images, header.str() + "\n" + scene_list, gallery, convergence,
               bests);
  for (const std::string& b : bests) std::printf("%s\n", b.c_str());
  for (const SceneImages& s : scene_images)
    if (convergence)
      std::printf(
          "convergence %s: truth K vs 2K %.2f dB; largest change of a preset's PSNR "
          "%.3f dB\n",
          s.name.c_str(), s.truth_k_vs_2k_psnr, s.max_convergence_delta);
  std::printf("wrote %s (with eval.csv, eval.json, chart_psnr and chart_ssim .svg/.png%s)\n",
              (out_dir / "report.md").string().c_str(), gallery ? ", gallery/" : "");
  return 0;
}

}  // namespace dofcli
