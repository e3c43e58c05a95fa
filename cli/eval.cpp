// dof eval: the flags of the evaluation, whose harness is the eval module (eval/run.h): every
// preset of every method on the project scenes, timed and scored against the thin-lens ground
// truth. This file parses and checks the flags and hands eval the ground-truth cache and the
// image writer.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "eval/run.h"
#include "eval/scenes.h"
#include "eval/shots.h"
#include "image_io.h"
#include "truth_cache.h"

#ifndef BOKEH_SCENE_DIR
#define BOKEH_SCENE_DIR "build/assets"
#endif

namespace dofcli {

int run_eval(std::span<const std::string> argv) {
  Args args({
      {"shots", "LIST", "all",
       "comma-separated shots (eval/shots.h: " + eval::shot_names(", ") + "); all: every one"},
      {"scenes", "LIST", "all",
       "comma-separated project scenes (" + eval::scene_names(", ") +
           "): only the chosen shots of these"},
      {"scene-dir", "DIR", BOKEH_SCENE_DIR, "where the generated .glb scenes are"},
      {"width", "PX", "960", "image width, pixels"},
      {"height", "PX", "540", "image height, pixels"},
      {"samples", "K", "2048", "ground-truth lens samples"},
      {"convergence", "", "off",
       "also render the truth with 2K samples (another scrambling: none shared) and report the "
       "change, in the whole frame and the halo and near-edge bands"},
      {"temporal-frames", "N", "5",
       "frames of a quarter-pixel camera pan for the flicker metric (0: skip it)"},
      {"temporal-samples", "K", "256", "lens samples of each flicker frame's truth"},
      {"max-coc", "PX", "auto",
       "CoC diameter clamp of every method; auto: the largest CoC the lens gives the shot's "
       "depths (near or far), so no blur is clamped (the truth has no clamp)"},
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
                  "Times every method and quality preset on the evaluation's shots of the "
                  "project scenes (named\ncamera poses and lenses, eval/shots.h) and scores it "
                  "against the thin-lens ground truth:\n PSNR (linear, tone-mapped), SSIM, and "
                  "the seed's failure modes: the halo band, the\nnear-edge band, bokeh shape "
                  "(IoU with the ideal disc, asymmetry, ripple, edge profile) and flicker\n"
                  "under a sub-pixel camera pan or the game's walk. Writes report.md (tables "
                  "B.1-B.3, best preset "
                  "per time budget),\neval.csv, eval.json, chart_psnr and chart_ssim (.svg, "
                  ".png) with the Pareto front, and a gallery\nwith error heat maps and crops. "
                  "Ground truths are cached, so a re-run only re-times and re-scores.")
            .c_str(),
        stdout);
    return 0;
  }
  eval::Options o;
  o.width = args.integer("width");
  o.height = args.integer("height");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw UsageError("--width and --height must be 16..8192");
  o.samples = args.integer("samples");
  o.runs = args.integer("runs");
  o.threads = args.integer("threads");
  o.temporal_frames = args.integer("temporal-frames");
  o.temporal_samples = args.integer("temporal-samples");
  if (o.samples < 1 || o.samples > 65536 || o.runs < 1 || o.threads < 0 || o.temporal_frames < 0 ||
      o.temporal_frames == 1 || o.temporal_samples < 1)
    throw UsageError(
        "--samples 1..65536, --runs >= 1, --threads >= 0, --temporal-frames 0 or >= 2, "
        "--temporal-samples >= 1");
  if (args.text("max-coc") != "auto") {
    o.max_coc_px = args.number("max-coc");
    if (!(o.max_coc_px >= 1.0f && o.max_coc_px <= 256.0f))
      throw UsageError("--max-coc must be auto or 1..256");
  }
  o.convergence = args.has("convergence");
  o.gallery = !args.has("no-gallery");
  const auto list = [&](const char* flag) {
    std::vector<std::string> items;
    std::stringstream ss(args.text(flag));
    for (std::string item; std::getline(ss, item, ',');) items.push_back(item);
    return items;
  };
  const std::vector<std::string> scenes = list("scenes");
  for (const std::string& name : scenes)
    if (name != "all" && !eval::find_scene_lens(name))
      throw UsageError("unknown scene '" + name + "' (" + eval::scene_names(", ") + ")");
  const auto chosen_scene = [&](const std::string& scene) {
    return args.text("scenes") == "all" ||
           std::find(scenes.begin(), scenes.end(), scene) != scenes.end();
  };
  if (args.text("shots") == "all") {
    for (const eval::Shot& s : eval::shots())
      if (chosen_scene(s.scene)) o.shots.push_back(s.name);
  } else {
    for (const std::string& name : list("shots")) {
      const eval::Shot* s = eval::find_shot(name);
      if (!s) throw UsageError("unknown shot '" + name + "' (" + eval::shot_names(", ") + ")");
      if (chosen_scene(s->scene)) o.shots.push_back(name);
    }
  }
  if (o.shots.empty()) throw UsageError("--shots and --scenes leave no shot to run");
  o.scene_dir = args.text("scene-dir");
  o.out_dir = args.text("out-dir");

  const bool use_cache = !args.has("no-cache");
  const std::filesystem::path cache_dir = args.has("cache-dir")
                                              ? std::filesystem::path(args.text("cache-dir"))
                                              : default_truth_cache_dir();
  std::map<std::string, std::uint64_t> hashes;  // each scene file is read once for its key
  eval::Services services;
  services.truth = [&](engine::Renderer& renderer, const std::string& scene_path,
                       std::uint64_t props_hash, const engine::Camera& camera,
                       const engine::RenderSettings& settings, const engine::ThinLensSettings& lens,
                       const std::string& label) {
    auto it = hashes.find(scene_path);
    if (it == hashes.end()) it = hashes.emplace(scene_path, scene_file_hash(scene_path)).first;
    // A shot's props make another scene: mixed into the key (a shot without keeps the
    // scene's own key, so its cached truths stay valid).
    std::uint64_t key = it->second;
    if (props_hash != 0) key = (key ^ props_hash) * 1099511628211ull + 0x9e3779b97f4a7c15ull;
    return cached_truth(renderer, {key, camera, settings, lens}, cache_dir, use_cache, label);
  };
  services.write_png = [](const std::string& path, const postfx::ConstRgbView& image) {
    write_rgb(path, image, OutputKind::Ldr8);
  };
  eval::run(o, services);
  return 0;
}

}  // namespace dofcli
