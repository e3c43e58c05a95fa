// The game with no window: a script drives it, frames go to files, and a CSV records each
// frame's timings and lens. Nothing is kept per frame (rows are written as they come and the
// statistics are running ones), so a run of any length, a soak, holds its memory flat.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "game/game.h"

namespace game {

struct FrameRecord {
  int frame = 0;
  double sim_time_s = 0;  // from the start of the lap (a soak replays the script)
  glm::vec3 eye{0.0f};
  float yaw_deg = 0, pitch_deg = 0;
  bool aiming = false;
  float aim_blend = 0;
  float crosshair_m = 0;  // the probe's reading of this frame
  float target_focus_m = 0, focus_m = 0;
  float focal_length_mm = 0, f_number = 0;
  FrameTimes times;
};

struct HeadlessOptions {
  std::string out_dir;         // frames and timing.csv; empty: write nothing
  std::string format = "png";  // png (tone-mapped) or exr (linear RGB + Z)
  bool progress = true;        // a progress bar on stderr
  int frame_every = 1;         // write one frame in N (timings are kept for all)
  // > 0: a soak. The script is played again and again (a fresh game each lap, the same frame
  // path and buffers) until this many wall-clock seconds have passed.
  double soak_s = 0;
  // Called with each frame's record as it is made (nothing else keeps it).
  std::function<void(const FrameRecord&)> on_frame;
  // For settings.path == Gl: makes the GL path's stage (on a context the caller holds).
  std::function<std::unique_ptr<PostFxStage>()> make_gl_stage;
};

// Frame times without keeping them: count, mean, extremes and quantiles from 1 %-wide
// logarithmic bins (so a median is within 0.5 % of the exact one), in constant memory.
class FrameTimeStats {
 public:
  void add(double ms);
  long count() const { return count_; }
  double mean_ms() const { return count_ ? sum_ms_ / static_cast<double>(count_) : 0.0; }
  double min_ms() const { return count_ ? min_ms_ : 0.0; }
  double max_ms() const { return count_ ? max_ms_ : 0.0; }
  double quantile_ms(double q) const;  // q in [0, 1]; 0 with no frames

 private:
  static constexpr int kBins = 2400;  // 1e-3 ms * 1.01^2400: beyond any frame
  std::array<long, kBins> bins_{};
  long count_ = 0;
  double sum_ms_ = 0, min_ms_ = 0, max_ms_ = 0;
};

// This process's resident memory (RSS) now, bytes; 0 where /proc/self/statm cannot be read.
std::size_t resident_bytes();

struct HeadlessSummary {
  long frames = 0;
  int laps = 0;             // times the script was played (1 unless a soak)
  double wall_s = 0;        // the whole run
  FrameTimeStats frame_ms;  // the frame path's wall time per frame
  // Resident memory once a tenth of the run is done (a soak's tenth of its time but not before
  // its first lap ends, else a tenth of the frames: start-up and the buffers' growth to what
  // the walk needs are behind), at the end, and the most seen (sampled about once a second).
  std::size_t rss_start_bytes = 0, rss_end_bytes = 0, rss_max_bytes = 0;
  double rss_start_at_s = 0;  // wall-clock seconds into the run of rss_start_bytes
};

// Plays the script from start to end at its fps (simulated time, so the run is the same on any
// machine), or laps of it for options.soak_s. Throws ScriptError / std::runtime_error.
HeadlessSummary play_headless(const engine::Scene& scene, const Script& script,
                              GameSettings settings, const HeadlessOptions& options);

// play_headless with every frame's record collected and returned (for short runs: the records
// grow with the run).
std::vector<FrameRecord> run_headless(const engine::Scene& scene, const Script& script,
                                      GameSettings settings, HeadlessOptions options);

}  // namespace game
