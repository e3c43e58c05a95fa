#include "game/headless.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace game {
namespace {

void draw_progress(int done, int total, double ms_per_frame) {
  // On a terminal the bar redraws in place; in a log, one line per tenth.
  static const bool tty = isatty(2) != 0;
  if (!tty && done * 10 / total == (done - 1) * 10 / total && done != total) return;
  constexpr int kWidth = 40;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "%s[%s] %d/%d frames, %.1f ms/frame", tty ? "\r" : "", bar.c_str(), done,
               total, ms_per_frame);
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

std::vector<FrameRecord> run_headless(const engine::Scene& scene, const Script& script,
                                      GameSettings settings, const HeadlessOptions& options) {
  apply_script_settings(script, settings);
  if (options.format != "png" && options.format != "exr")
    throw std::invalid_argument("frame format must be png or exr, not '" + options.format + "'");
  const bool write = !options.out_dir.empty();
  std::ofstream csv;
  if (write) {
    std::filesystem::create_directories(options.out_dir);
    const std::string csv_path = options.out_dir + "/timing.csv";
    csv.open(csv_path);
    if (!csv) throw std::runtime_error(csv_path + ": cannot write");
  }
  Game game(scene, settings);
  FramePath path(scene, settings.threads);
  if (settings.path == FramePathKind::Gl) {
    if (!options.make_gl_stage) throw std::invalid_argument("no GL path in this run");
    path.set_gl_stage(options.make_gl_stage());
  }
  ScriptPlayer player(script);
  InputState input;
  const int frames = std::max(1, static_cast<int>(std::lround(script.duration_s * script.fps)));
  std::vector<FrameRecord> records;
  records.reserve(static_cast<std::size_t>(frames));
  double total_ms = 0;
  std::vector<postfx::PassTime> method_passes;  // the CSV's per-pass columns
  for (int i = 0; i < frames; ++i) {
    game.advance(1.0 / script.fps, input, &player);
    game.take_requests();  // UI requests mean nothing here; screenshots: every frame is one
    path.render(game.camera(), game.settings(), game.coc(), game.ads().blend());
    game.set_crosshair_depth(path.probe(game.ads().probe()));

    FrameRecord r;
    r.frame = i;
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
    records.push_back(r);
    total_ms += r.times.total_ms;

    if (write) {
      const FrameTimes& t = r.times;
      if (i == 0) {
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
                    r.focal_length_mm, r.f_number, t.render_ms, t.setup_ms, t.raster_ms, t.light_ms,
                    t.dof.ms("coc"), t.dof.ms("downsample"), blur_ms, t.dof.ms("composite"),
                    t.dof.total_ms(), t.display_ms, t.total_ms);
      csv << line;
      for (const postfx::PassTime& p : method_passes) {
        std::snprintf(line, sizeof line, ",%.3f", t.dof.ms(p.name));
        csv << line;
      }
      csv << "\n";
      if (i % std::max(1, options.frame_every) == 0) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%05d.%s", i, options.format.c_str());
        const std::string file = options.out_dir + name;
        if (options.format == "png")
          write_rgba8(file, path.rgba().data(), path.frame().width(), path.frame().height());
        else
          write_exr(file, path.blurred(), path.frame());
      }
    }
    // Redrawn once per percent (and at the end), not per frame: a log file stays short.
    if (options.progress && ((i + 1) * 100 / frames != i * 100 / frames || i + 1 == frames))
      draw_progress(i + 1, frames, total_ms / (i + 1));
  }
  if (write && !csv) throw std::runtime_error(options.out_dir + "/timing.csv: write failed");
  return records;
}

}  // namespace game
