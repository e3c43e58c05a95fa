// dof eval's harness: every preset (eval/presets.h) on each shot (eval/shots.h) with its
// lens, timed on the CPU (the median of N runs per pass) and scored against the thin-lens
// ground truth over the whole image and where the seed's methods fail (halo band, near-edge
// band, bokeh shape, temporal flicker). Writes eval.csv and eval.json (eval/fields.h),
// chart_psnr and chart_ssim (.svg, .png) with the Pareto front, the gallery, and report.md
// with the best preset per time budget and the seed's tables B.1-B.3 redone for our passes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "postfx/image.h"

namespace eval {

struct Options {
  std::vector<std::string> shots;   // names from shots() (eval/shots.h), in the order to run
  std::filesystem::path scene_dir;  // where SCENE.glb are
  std::filesystem::path out_dir;    // created if missing
  int width = 960, height = 540;
  int samples = 2048;          // ground-truth lens samples
  int temporal_frames = 5;     // frames of a panning shot's flicker; 0: no flicker metric
  int temporal_samples = 256;  // lens samples of each pan frame's truth
  float max_coc_px = 0;        // every method's CoC clamp; 0: the lens's CoC at infinity
  int runs = 5;                // timed runs per preset (after one that warms the buffers)
  int threads = 2;             // post-FX threads
  bool convergence = false;    // also score against a truth with 2K samples
  bool gallery = true;
  std::string who = "dof eval";  // prefix of progress and warning lines
};

// What the harness gets from its caller, so it needs no image files or caches of its own.
struct Services {
  // The thin-lens render of the scene at `scene_path`, plus the shot's props (props_hash: 0
  // for none, else what eval/shots.h's shot_scene() gave), that `renderer` draws, from a cache
  // or rendered (with progress under `label`).
  std::function<engine::Frame(engine::Renderer& renderer, const std::string& scene_path,
                              std::uint64_t props_hash, const engine::Camera& camera,
                              const engine::RenderSettings& settings,
                              const engine::ThinLensSettings& lens, const std::string& label)>
      truth;
  // Writes a linear image as a tone-mapped 8-bit sRGB PNG (clamped, no exposure).
  std::function<void(const std::string& path, const postfx::ConstRgbView& image)> write_png;
};

// Runs everything and writes the outputs; progress goes to stderr, the best preset per time
// budget and the files written to stdout. Throws std::runtime_error (a scene that does not
// load, has no camera, or an output folder that cannot be made).
void run(const Options& options, const Services& services);

}  // namespace eval
