// The game with no window: a script drives it, frames go to files, and a CSV records each
// frame's timings and lens.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "game/game.h"

namespace game {

struct HeadlessOptions {
  std::string out_dir;         // frames and timing.csv; empty: write nothing
  std::string format = "png";  // png (tone-mapped) or exr (linear RGB + Z)
  bool progress = true;        // a progress bar on stderr
  int frame_every = 1;         // write one frame in N (timings are kept for all)
  // For settings.path == Gl: makes the GL path's stage (on a context the caller holds).
  std::function<std::unique_ptr<PostFxStage>()> make_gl_stage;
};

struct FrameRecord {
  int frame = 0;
  double sim_time_s = 0;
  glm::vec3 eye{0.0f};
  float yaw_deg = 0, pitch_deg = 0;
  bool aiming = false;
  float aim_blend = 0;
  float crosshair_m = 0;  // the probe's reading of this frame
  float target_focus_m = 0, focus_m = 0;
  float focal_length_mm = 0, f_number = 0;
  FrameTimes times;
};

// Runs the script from start to end at its fps (simulated time, so the run is the same on any
// machine) and returns every frame's record. Throws ScriptError / std::runtime_error.
std::vector<FrameRecord> run_headless(const engine::Scene& scene, const Script& script,
                                      GameSettings settings, const HeadlessOptions& options);

}  // namespace game
