#include "game/headless.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "base/timing.h"

namespace game {
namespace {

// done of total units ("frames", or a soak's "s").
void draw_progress(int done, int total, const char* unit, double ms_per_frame) {
  // On a terminal the bar redraws in place; in a log, one line per tenth.
  static const bool tty = isatty(2) != 0;
  if (!tty && done * 10 / total == (done - 1) * 10 / total && done != total) return;
  constexpr int kWidth = 40;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "%s[%s] %d/%d %s, %.1f ms/frame", tty ? "\r" : "", bar.c_str(), done, total,
               unit, ms_per_frame);
  if (done == total || !tty) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// The passes every method runs; the rest are the method's own (its blur).
constexpr const char* kSharedPasses[] = {"coc", "downsample", "composite"};

bool shared_pass(const std::string& name) {
  for (const char* s : kSharedPasses)
    if (name == s) return true;
  return false;
}

// timing.csv's columns: the same first columns for every method (blur_ms is all of the
// method's own passes together), then one pass_<name>_ms column per pass of the method's own,
// in the order they ran (spaces in a name become _). A headless run keeps one method, so the
// header holds for the whole file.
std::string csv_header(const std::vector<postfx::PassTime>& method_passes) {
  std::string h =
      "frame,sim_time_s,eye_x,eye_y,eye_z,yaw_deg,pitch_deg,aiming,aim_blend,crosshair_m,"
      "target_focus_m,focus_m,focal_length_mm,f_number,render_ms,setup_ms,raster_ms,light_ms,"
      "coc_ms,downsample_ms,blur_ms,composite_ms,dof_ms,display_ms,frame_ms";
  for (const postfx::PassTime& p : method_passes) {
    std::string name = p.name;
    std::replace(name.begin(), name.end(), ' ', '_');
    h += ",pass_" + name + "_ms";
  }
  return h + "\n";
}

}  // namespace

void FrameTimeStats::add(double ms) {
  if (!std::isfinite(ms)) return;
  min_ms_ = count_ ? std::min(min_ms_, ms) : ms;
  max_ms_ = count_ ? std::max(max_ms_, ms) : ms;
  ++count_;
  sum_ms_ += ms;
  const double b = std::floor(std::log(std::max(ms, 1e-3) / 1e-3) / std::log(1.01));
  ++bins_[static_cast<std::size_t>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)))];
}

double FrameTimeStats::quantile_ms(double q) const {
  if (count_ == 0) return 0;
  if (q <= 0) return min_ms_;
  if (q >= 1) return max_ms_;
  const long rank =
      std::clamp(static_cast<long>(std::floor(q * static_cast<double>(count_))), 0L, count_ - 1);
  long seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen > rank)  // the bin's geometric middle, within the frames actually seen
      return std::clamp(1e-3 * std::pow(1.01, b + 0.5), min_ms_, max_ms_);
  }
  return max_ms_;
}

std::size_t resident_bytes() {
  // statm: total and resident pages.
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long total = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &total, &resident);
  std::fclose(f);
  return n == 2 ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

HeadlessSummary play_headless(const engine::Scene& scene, const Script& script,
                              GameSettings settings, const HeadlessOptions& options) {
  apply_script_settings(script, settings);
  if (options.format != "png" && options.format != "exr")
    throw std::invalid_argument("frame format must be png or exr, not '" + options.format + "'");
  if (!(options.soak_s >= 0) || options.soak_s > 1e7)
    throw std::invalid_argument("soak time must be 0..1e7 s");
  const bool write = !options.out_dir.empty();
  std::ofstream csv;
  if (write) {
    std::filesystem::create_directories(options.out_dir);
    const std::string csv_path = options.out_dir + "/timing.csv";
    csv.open(csv_path);
    if (!csv) throw std::runtime_error(csv_path + ": cannot write");
  }
  FramePath path(scene, settings.threads);
  if (settings.path == FramePathKind::Gl) {
    if (!options.make_gl_stage) throw std::invalid_argument("no GL path in this run");
    path.set_gl_stage(options.make_gl_stage());
  }
  const bool soak = options.soak_s > 0;
  const int lap_frames = std::max(1, static_cast<int>(std::lround(script.duration_s * script.fps)));
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed_s = [&] { return base::ms_since(t0) / 1000.0; };
  HeadlessSummary sum;
  bool have_start_rss = false;
  double next_rss_sample_s = 0;
  auto sample_rss = [&](double now_s) {
    const std::size_t rss = resident_bytes();
    sum.rss_max_bytes = std::max(sum.rss_max_bytes, rss);
    next_rss_sample_s = now_s + 1.0;
    return rss;
  };
  std::vector<postfx::PassTime> method_passes;  // the CSV's per-pass columns
  int shown = -1;                               // the progress bar's last step
  int frame = 0;
  for (bool more = true; more;) {
    // Each lap a fresh game on the same frame path: what a long session keeps (buffers,
    // chains, threads) is kept; what one game allocates is freed at the lap's end.
    Game game(scene, settings);
    ScriptPlayer player(script);
    InputState input;
    ++sum.laps;
    for (int i = 0; i < lap_frames && more; ++i, ++frame) {
      game.advance(1.0 / script.fps, input, &player);
      game.take_requests();  // UI requests mean nothing here; screenshots: every frame is one
      path.render(game.camera(), game.settings(), game.coc(), game.ads().blend());
      game.set_crosshair_depth(path.probe(game.ads().probe()));

      FrameRecord r;
      r.frame = frame;
      r.sim_time_s = game.sim_time_s();
      r.eye = game.player().eye();
      r.yaw_deg = game.player().yaw_deg();
      r.pitch_deg = game.player().pitch_deg();
      r.aiming = game.ads().aiming();
      r.aim_blend = game.ads().blend();
      r.crosshair_m = game.crosshair_depth_m();
      r.target_focus_m = game.ads().target_focus_m();
      r.focus_m = game.coc().lens.focus_m;
      r.focal_length_mm = game.focal_length_mm();
      r.f_number = game.ads().f_number();
      r.times = path.times();
      sum.frame_ms.add(r.times.total_ms);
      ++sum.frames;
      if (options.on_frame) options.on_frame(r);

      if (write) {
        const FrameTimes& t = r.times;
        if (frame == 0) {
          for (const postfx::PassTime& p : t.dof.passes)
            if (!shared_pass(p.name)) method_passes.push_back(p);
          csv << csv_header(method_passes);
        }
        double blur_ms = 0;
        for (const postfx::PassTime& p : t.dof.passes)
          if (!shared_pass(p.name)) blur_ms += p.ms;
        char line[1024];
        std::snprintf(line, sizeof line,
                      "%d,%.6f,%.4f,%.4f,%.4f,%.3f,%.3f,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,"
                      "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f",
                      r.frame, r.sim_time_s, r.eye.x, r.eye.y, r.eye.z, r.yaw_deg, r.pitch_deg,
                      r.aiming ? 1 : 0, r.aim_blend, r.crosshair_m, r.target_focus_m, r.focus_m,
                      r.focal_length_mm, r.f_number, t.render_ms, t.setup_ms, t.raster_ms,
                      t.light_ms, t.dof.ms("coc"), t.dof.ms("downsample"), blur_ms,
                      t.dof.ms("composite"), t.dof.total_ms(), t.display_ms, t.total_ms);
        csv << line;
        for (const postfx::PassTime& p : method_passes) {
          std::snprintf(line, sizeof line, ",%.3f", t.dof.ms(p.name));
          csv << line;
        }
        csv << "\n";
        if (frame % std::max(1, options.frame_every) == 0) {
          char name[64];
          std::snprintf(name, sizeof name, "/frame_%05d.%s", frame, options.format.c_str());
          const std::string file = options.out_dir + name;
          if (options.format == "png")
            write_rgba8(file, path.rgba().data(), path.frame().width(), path.frame().height());
          else
            write_exr(file, path.blurred(), path.frame());
        }
      }

      const double now_s = elapsed_s();
      const bool lap_done = i + 1 == lap_frames;
      more = soak ? now_s < options.soak_s : !lap_done;
      // The start of the measured span: a tenth into the run, and for a soak not before the
      // first lap is over (by then the walk has shown everything it shows, and every buffer
      // has grown to what the walk needs).
      const bool start = soak ? now_s >= options.soak_s / 10 && (sum.laps > 1 || lap_done)
                              : (i + 1) * 10 >= lap_frames;
      if (!have_start_rss && start) {
        sum.rss_start_bytes = sample_rss(now_s);
        sum.rss_start_at_s = now_s;
        have_start_rss = true;
      } else if (now_s >= next_rss_sample_s) {
        sample_rss(now_s);
      }
      // Redrawn once per percent (and at the end), not per frame: a log file stays short.
      if (options.progress) {
        const int total = soak ? static_cast<int>(std::ceil(options.soak_s)) : lap_frames;
        const int done = soak ? std::min(total, static_cast<int>(now_s)) : i + 1;
        const int step = done * 100 / std::max(1, total);
        if (step != shown || !more) {
          draw_progress(more ? done : total, total, soak ? "s" : "frames", sum.frame_ms.mean_ms());
          shown = step;
        }
      }
    }
  }
  if (write && !csv) throw std::runtime_error(options.out_dir + "/timing.csv: write failed");
  sum.wall_s = elapsed_s();
  sum.rss_end_bytes = sample_rss(sum.wall_s);
  if (!have_start_rss) sum.rss_start_bytes = sum.rss_end_bytes;
  return sum;
}

std::vector<FrameRecord> run_headless(const engine::Scene& scene, const Script& script,
                                      GameSettings settings, HeadlessOptions options) {
  std::vector<FrameRecord> records;
  auto forward = std::move(options.on_frame);
  options.on_frame = [&](const FrameRecord& r) {
    records.push_back(r);
    if (forward) forward(r);
  };
  play_headless(scene, script, settings, options);
  return records;
}

}  // namespace game
