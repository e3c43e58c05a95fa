#include "eval/run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <tuple>
#include <utility>

#include "base/srgb.h"
#include "engine/scene.h"
#include "eval/chart.h"
#include "eval/fields.h"
#include "eval/metrics.h"
#include "eval/presets.h"
#include "eval/scenes.h"
#include "eval/shots.h"
#include "gallery.h"
#include "report.h"

namespace eval {
namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The chain's time: after one run that warms the buffers, `runs` timed runs; the median of
// each pass and of the total.
postfx::PassTimes time_chain(postfx::DepthOfField& dof, const engine::Frame& sharp,
                             postfx::RgbImage& out, int runs, double* total_ms) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> per_pass;
  std::vector<double> totals;
  for (int r = 0; r < runs + 1; ++r) {
    postfx::PassTimes pt;
    dof.apply(sharp.color(), sharp.depth_view(), out.view(), &pt);
    if (r == 0) continue;
    if (names.empty())
      for (const postfx::PassTime& p : pt.passes) names.push_back(p.name);
    per_pass.resize(names.size());
    for (std::size_t i = 0; i < names.size() && i < pt.passes.size(); ++i)
      per_pass[i].push_back(pt.passes[i].ms);
    totals.push_back(pt.total_ms());
  }
  postfx::PassTimes medians;
  for (std::size_t i = 0; i < names.size(); ++i)
    medians.passes.push_back({names[i], median(per_pass[i])});
  *total_ms = median(totals);
  return medians;
}

// What a shot's regions are, from the sharp frame and its CoC (the same for every preset).
struct Regions {
  Mask everything, halo, near;
  std::vector<Highlight> lights;
  std::vector<std::vector<double>> truth_profiles;
  std::vector<std::vector<double>> truth_sectors;  // sector_means() of each light in the truth
  MinimumCounts minimum;
  std::optional<SsimReference> truth_ssim;  // the truth's side of every preset's SSIM
};

// The pixels where the truth changes by more than 2/255 (tone-mapped, any channel) from one
// flicker frame to the next, a mean over the frame pairs.
std::size_t moving_pixels(const std::vector<postfx::ConstRgbView>& truth) {
  if (truth.size() < 2) return 0;
  std::size_t n = 0;
  const auto encode = [](float v) { return base::linear_to_srgb(std::clamp(v, 0.0f, 1.0f)); };
  for (std::size_t t = 0; t + 1 < truth.size(); ++t)
    for (int y = 0; y < truth[t].height(); ++y)
      for (int x = 0; x < truth[t].width(); ++x) {
        bool moved = false;
        for (int c = 0; c < 3 && !moved; ++c)
          moved = std::abs(encode(truth[t + 1].c[c].at(x, y)) - encode(truth[t].c[c].at(x, y))) >
                  2.0f / 255.0f;
        n += moved;
      }
  return n / (truth.size() - 1);
}

// Scores one preset's output (and its flicker over the shot's flicker frames) into the row.
// A failure-mode score is measured only where its region reaches the stated minimum, so a
// handful of pixels does not make a score.
void score(Row& row, postfx::DepthOfField& dof, const postfx::RgbImage& out,
           const engine::Frame& truth, const Regions& g,
           const std::vector<engine::Frame>& pan_input,
           const std::vector<postfx::ConstRgbView>& pan_truth) {
  row.psnr_linear = psnr_linear(out.view(), truth.color(), g.everything);
  row.psnr_srgb = psnr_srgb(out.view(), truth.color(), g.everything);
  const std::vector<double> ssim_map = g.truth_ssim->map(out.view());  // one for every region
  row.ssim = mean_over(ssim_map, g.everything);
  if (row.counts.halo_pixels >= g.minimum.band_pixels) {
    row.halo_psnr = psnr_srgb(out.view(), truth.color(), g.halo);
    row.halo_psnr_linear = psnr_linear(out.view(), truth.color(), g.halo);
    row.halo_ssim = mean_over(ssim_map, g.halo);
  }
  if (row.counts.near_pixels >= g.minimum.band_pixels) {
    row.near_psnr = psnr_srgb(out.view(), truth.color(), g.near);
    row.near_psnr_linear = psnr_linear(out.view(), truth.color(), g.near);
    row.near_ssim = mean_over(ssim_map, g.near);
  }
  if (row.counts.highlights >= g.minimum.highlights) {
    std::array<double, 6> sum{};
    for (std::size_t i = 0; i < g.lights.size(); ++i) {
      const BokehShape b =
          bokeh_shape(out.view(), g.lights[i], g.truth_profiles[i], g.truth_sectors[i]);
      sum[0] += b.iou;
      sum[1] += b.asymmetry;
      sum[2] += b.ripple;
      sum[3] += b.edge_error;
      const HighlightMatch m = match_highlight(out.view(), truth.color(), g.lights[i]);
      sum[4] += m.energy_ratio;
      sum[5] += m.iou;
    }
    const double n = static_cast<double>(g.lights.size());
    row.bokeh_iou = sum[0] / n;
    row.bokeh_asymmetry = sum[1] / n;
    row.bokeh_ripple = sum[2] / n;
    row.bokeh_edge = sum[3] / n;
    row.highlight_energy = sum[4] / n;
    row.highlight_iou = sum[5] / n;
  }
  if (pan_truth.size() >= 2 && row.counts.moving_pixels >= g.minimum.band_pixels) {
    const int width = out.width(), height = out.height();
    std::vector<postfx::RgbImage> outs;
    std::vector<postfx::ConstRgbView> views;
    for (const engine::Frame& f : pan_input) {
      outs.emplace_back(width, height);
      dof.apply(f.color(), f.depth_view(), outs.back().view());
    }
    for (const auto& o : outs) views.push_back(o.view());
    row.flicker = flicker(views, pan_truth);
  }
}

// Per preset, the means over the shots: the charts, and the best under each time budget.
std::vector<std::string> write_charts(const Options& o, const std::vector<Row>& rows) {
  struct Sum {
    double ms = 0, psnr = 0, ssim = 0, n = 0;
    std::size_t group = 0;
  };
  std::map<std::string, Sum> sums;
  for (const Row& r : rows) {
    Sum& a = sums[r.preset];
    a.ms += r.ms;
    a.psnr += r.psnr_srgb;
    a.ssim += r.ssim;
    a.n += 1;
    a.group = r.method_index;
  }
  std::vector<ChartPoint> psnr_points, ssim_points;
  for (const auto& [name, a] : sums) {
    psnr_points.push_back({name, a.ms / a.n, a.psnr / a.n, a.group});
    ssim_points.push_back({name, a.ms / a.n, a.ssim / a.n, a.group});
  }
  const ChartSpec psnr_spec{"PSNR, tone-mapped sRGB, dB (mean over shots)", 1.0};
  const ChartSpec ssim_spec{"SSIM (mean over shots)", 0.01};
  std::ofstream(o.out_dir / "chart_psnr.svg") << chart_svg(psnr_points, psnr_spec);
  std::ofstream(o.out_dir / "chart_ssim.svg") << chart_svg(ssim_points, ssim_spec);
  for (const auto& [file, points, spec] : {std::tuple{"chart_psnr.png", psnr_points, psnr_spec},
                                           std::tuple{"chart_ssim.png", ssim_points, ssim_spec}}) {
    const std::string why = write_chart_png((o.out_dir / file).string(), points, spec);
    if (!why.empty())
      std::fprintf(stderr, "%s: warning: %s: %s\n", o.who.c_str(), file, why.c_str());
  }
  std::vector<ChartPoint> by_accuracy = psnr_points;
  std::sort(by_accuracy.begin(), by_accuracy.end(),
            [](const auto& a, const auto& b) { return a.value > b.value; });
  std::vector<std::string> bests;
  for (const double budget : {2.0, 5.0, 10.0}) {
    for (const ChartPoint& p : by_accuracy)
      if (p.ms <= budget) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "best under %g ms at %dx%d: %s (%.2f ms, PSNR sRGB %.2f dB)", budget, o.width,
                      o.height, p.label.c_str(), p.ms, p.value);
        bests.push_back(line);
        break;
      }
  }
  return bests;
}

}  // namespace

void run(const Options& o, const Services& services) {
  const int width = o.width, height = o.height;
  const bool auto_max_coc = o.max_coc_px <= 0;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + o.out_dir.string() + ": " + ec.message());

  std::vector<Row> rows;
  std::vector<ShotSummary> summaries;
  const std::vector<EvalPreset> all = eval_presets();
  const std::vector<std::string> crops = crop_presets(all);
  const MinimumCounts minimum = minimum_counts(width, height);
  std::map<std::string, engine::Scene> loaded;  // each scene file is read once
  for (std::size_t si = 0; si < o.shots.size(); ++si) {
    const Shot* shot = find_shot(o.shots[si]);
    if (!shot) throw std::runtime_error("unknown shot '" + o.shots[si] + "'");
    const postfx::ThinLens& lens = shot->lens;
    const std::string path = (o.scene_dir / (shot->scene + ".glb")).string();
    auto scene_it = loaded.find(shot->scene);
    if (scene_it == loaded.end()) {
      scene_it = loaded.emplace(shot->scene, engine::load_gltf(path)).first;
      if (!scene_it->second.camera) throw std::runtime_error(path + " has no camera");
    }
    const float aspect = static_cast<float>(width) / height;
    const engine::Camera camera = shot_camera(*shot, *scene_it->second.camera, aspect);
    std::uint64_t props_hash = 0;
    std::optional<engine::Scene> with_props;
    if (shot->props) with_props = shot_scene(scene_it->second, *shot, camera, aspect, &props_hash);
    engine::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    engine::Renderer renderer(with_props ? *with_props : scene_it->second, 0);
    engine::Frame sharp;
    renderer.render(camera, settings, sharp);
    const std::string label = o.who + ": " + shot->name + " [" + std::to_string(si + 1) + "/" +
                              std::to_string(o.shots.size()) + "]";
    const auto truth_of = [&](const engine::Camera& c, const engine::ThinLensSettings& l,
                              const std::string& what) {
      return services.truth(renderer, path, props_hash, c, settings, l, label + " " + what);
    };
    const engine::ThinLensSettings thin_lens{lens, o.samples};
    const engine::Frame truth = truth_of(camera, thin_lens, "truth");
    ShotSummary summary;
    summary.name = shot->name;
    summary.scene = shot->scene;
    summary.what = shot->what;
    summary.motion = shot->motion;
    engine::Frame truth_2k;
    if (o.convergence) {
      engine::ThinLensSettings twice = thin_lens;
      twice.samples = 2 * o.samples;
      // Another scrambling: the reference shares no sample with the truth, so the difference
      // measures the truth's error (plus the reference's own, smaller) rather than half of it.
      twice.sequence = 1;
      truth_2k = truth_of(camera, twice, "truth, 2K samples");
      summary.truth_k_vs_2k_psnr =
          psnr_srgb(truth.color(), truth_2k.color(), everything(width, height));
    }
    // The flicker frames: a panning shot moves sideways a quarter pixel (at the focus
    // distance) a frame; a path shot takes its path's poses. The methods get anti-aliased
    // input (16 jittered pinhole renders), or the renderer's stair-stepping would swamp their
    // own shimmer.
    std::vector<engine::Camera> moves;
    if (o.temporal_frames >= 2 && shot->motion == Motion::Pan) {
      const glm::vec3 right = glm::normalize(glm::cross(camera.forward, camera.up));
      const float step_m = 0.25f * 2.0f * lens.focus_m * std::tan(0.5f * camera.yfov) / height;
      for (int t = 0; t < o.temporal_frames; ++t) {
        engine::Camera moved = camera;
        moved.position += right * (step_m * static_cast<float>(t));
        moves.push_back(moved);
      }
    } else if (o.temporal_frames >= 2 && shot->motion == Motion::Path) {
      for (const Pose& p : shot->path) moves.push_back(posed_camera(camera, p));
    }
    std::vector<engine::Frame> pan_input, pan_truth;
    for (std::size_t t = 0; t < moves.size(); ++t) {
      const std::string frame_label =
          "flicker frame " + std::to_string(t + 1) + "/" + std::to_string(moves.size());
      pan_input.push_back(truth_of(
          moves[t],
          {base::ThinLens::pinhole(lens.focal_length_mm, lens.focus_m, lens.sensor_width_mm), 16},
          frame_label + " input"));
      pan_truth.push_back(truth_of(moves[t], {lens, o.temporal_samples}, frame_label + " truth"));
    }
    std::vector<postfx::ConstRgbView> pan_truth_views;
    for (const engine::Frame& f : pan_truth) pan_truth_views.push_back(f.color());

    Regions regions;
    regions.everything = everything(width, height);
    regions.minimum = minimum;
    regions.truth_ssim.emplace(truth.color());
    std::optional<SceneGallery> gallery;
    if (o.gallery)
      gallery.emplace(services, o.out_dir, shot->name, crops, truth.color(), sharp.color());
    double max_delta = 0;
    for (std::size_t pi = 0; pi < all.size(); ++pi) {
      const EvalPreset& preset = all[pi];
      postfx::DofSettings s = preset.settings;
      s.coc.lens = lens;
      // A method that draws round discs only runs with the round aperture of the same f-number:
      // its best attempt at a shaped truth, which the shape scores then show.
      if (!postfx::find_method(s.method)->shapes_aperture) s.coc.lens.aperture = {};
      s.coc.max_coc_px =
          auto_max_coc ? postfx::physical_max_coc(s.coc.lens, sharp.depth_view()) : o.max_coc_px;
      s.threads = o.threads;
      postfx::DepthOfField dof(s);
      postfx::RgbImage out(width, height);
      Row row;
      row.passes = time_chain(dof, sharp, out, o.runs, &row.ms);
      if (pi == 0) {  // the regions are the same for every preset
        // From the lens's own CoC, not a method's clamped one: the methods' clamp (the CoC at
        // infinity) bounds far blur only, and a near occluder blurs past it in the truth.
        const float scale = postfx::thin_lens_scale_px(lens, width);
        postfx::Plane coc(width, height);
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x)
            coc.at(x, y) = scale * (1.0f - lens.focus_m / sharp.depth_view().at(x, y));
        regions.halo = halo_band(sharp.depth_view(), coc.view(), 8);
        regions.near = near_edge_band(sharp.depth_view(), coc.view());
        regions.lights = find_highlights(sharp.color(), coc.view());
        for (const Highlight& h : regions.lights) {
          regions.truth_profiles.push_back(radial_profile(truth.color(), h));
          regions.truth_sectors.push_back(sector_means(truth.color(), h));
        }
        summary.counts.highlights = regions.lights.size();
        summary.counts.halo_pixels = regions.halo.count();
        summary.counts.near_pixels = regions.near.count();
        summary.counts.moving_pixels = moving_pixels(pan_truth_views);
        if (o.convergence) {
          if (summary.counts.halo_pixels > 0)
            summary.truth_k_vs_2k_halo_psnr =
                psnr_srgb(truth.color(), truth_2k.color(), regions.halo);
          if (summary.counts.near_pixels > 0)
            summary.truth_k_vs_2k_near_psnr =
                psnr_srgb(truth.color(), truth_2k.color(), regions.near);
        }
      }
      row.shot = shot->name;
      row.scene = shot->scene;
      row.preset = preset.name;
      row.method = preset.method->name;
      row.method_index = preset.method_index;
      row.working_bytes = dof.working_bytes();
      row.counts = summary.counts;
      score(row, dof, out, truth, regions, pan_input, pan_truth_views);
      if (o.convergence) {
        row.psnr_srgb_2k = psnr_srgb(out.view(), truth_2k.color(), regions.everything);
        max_delta = std::max(max_delta, std::abs(row.psnr_srgb_2k - row.psnr_srgb));
      }
      if (gallery) gallery->add(preset.name, std::move(out));  // out is not used after this
      std::fprintf(stderr,
                   "%s: %-22s %7.2f ms  PSNR %6.2f dB (sRGB %6.2f)  SSIM %.4f  halo %s  near %s  "
                   "bokeh IoU %s  flicker %s\n",
                   label.c_str(), preset.name.c_str(), row.ms, row.psnr_linear, row.psnr_srgb,
                   row.ssim, format_number(row.halo_psnr, 2).c_str(),
                   format_number(row.near_psnr, 2).c_str(), format_number(row.bokeh_iou, 3).c_str(),
                   format_number(row.flicker, 2).c_str());
      rows.push_back(std::move(row));
    }
    if (o.convergence) summary.max_convergence_delta = max_delta;
    if (gallery) summary.crops = gallery->write_crops(regions.halo, regions.near, regions.lights);
    summaries.push_back(std::move(summary));
  }

  const std::vector<std::string> bests = write_charts(o, rows);
  const std::vector<Field> table = fields(rows);
  const std::string target = postfx::to_string(postfx::best_target());
  {
    std::ofstream csv(o.out_dir / "eval.csv");
    write_csv(csv, table, rows);
    std::ofstream json(o.out_dir / "eval.json");
    const auto count = [](int v) { return Value(static_cast<std::size_t>(v)); };
    write_json(json,
               {{"width", count(width)},
                {"height", count(height)},
                {"samples", count(o.samples)},
                {"temporal_frames", count(o.temporal_frames)},
                {"threads", count(o.threads)},
                {"target", Value(target)}},
               table, rows);
  }
  std::ostringstream header;
  header << width << "x" << height << ", ground truth " << o.samples << " lens samples, CoC clamp "
         << (auto_max_coc ? std::string("at the largest CoC the lens gives the shot's depths")
                          : format_number(o.max_coc_px, 1) + " px")
         << ", post-FX " << o.threads << " threads, SIMD target " << target << ", median of "
         << o.runs << " timed runs; flicker over " << o.temporal_frames
         << " frames of a quarter-pixel pan, or a path shot's frames (truth " << o.temporal_samples
         << " samples each).";
  write_report(o.out_dir, {rows, table, summaries, header.str(), minimum, bests, crops, o.gallery,
                           o.convergence});
  for (const std::string& b : bests) std::printf("%s\n", b.c_str());
  for (const ShotSummary& s : summaries)
    if (o.convergence)
      std::printf(
          "convergence %s: truth K vs 2K %.2f dB (halo band %.2f, near-edge band %.2f); "
          "largest change of a preset's PSNR %.3f dB\n",
          s.name.c_str(), s.truth_k_vs_2k_psnr, s.truth_k_vs_2k_halo_psnr,
          s.truth_k_vs_2k_near_psnr, s.max_convergence_delta);
  std::printf("wrote %s (with eval.csv, eval.json, chart_psnr and chart_ssim .svg/.png%s)\n",
              (o.out_dir / "report.md").string().c_str(), o.gallery ? ", gallery/" : "");
}

}  // namespace eval
