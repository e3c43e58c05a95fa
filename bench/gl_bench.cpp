// The same frame through the CPU SIMD post-FX and the GL path, pass by pass, on this machine
// in one run; and the software renderer against the GL renderer on the project's scenes.
// Prints Markdown tables (README, "The GL path") with GL_RENDERER and the ratios.
//
//   gl_bench [--width 1920 --height 1080] [--runs 7] [--threads 0] [--out FILE.md]
//            [--presets medium|all|NAME,NAME...]
//
// The presets are the postfx registry's: by default each method's "medium" tier preset (its
// first preset when it has no tiers), "all" for every preset, or a list of preset names. Each
// method's rows are its passes as DepthOfField::pass_names() lists them.
//
// CPU times are wall clock around each pass (DepthOfField::apply's PassTimes); GL times are
// GPU timer queries around each pass (GL_TIMESTAMP; on llvmpipe the "GPU" is these same CPU
// cores). Each figure is the median of --runs frames after one warm-up frame (which on the
// GL path also compiles the shaders).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "base/timing.h"
#include "engine/renderer.h"
#include "engine/scene.h"
#include "engine_gl/renderer_gl.h"
#include "glpath/context.h"
#include "glpath/gl.h"
#include "postfx/dof.h"
#include "postfx_gl/dof_gl.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

using base::ms_since;

struct Options {
  int width = 1920, height = 1080, runs = 7, threads = 0;
  std::string out, presets = "medium";
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "gl_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--width")
      o.width = std::stoi(value());
    else if (a == "--height")
      o.height = std::stoi(value());
    else if (a == "--runs")
      o.runs = std::stoi(value());
    else if (a == "--threads")
      o.threads = std::stoi(value());
    else if (a == "--out")
      o.out = value();
    else if (a == "--presets")
      o.presets = value();
    else {
      std::fprintf(stderr, "gl_bench: unknown argument '%s'\n", a.c_str());
      std::exit(2);
    }
  }
  if (o.width < 16 || o.height < 16 || o.runs < 1 || o.threads < 0) {
    std::fprintf(stderr, "gl_bench: bad size, runs or threads\n");
    std::exit(2);
  }
  return o;
}

struct Preset {
  std::string name;
  postfx::DofSettings settings;
};

std::vector<Preset> presets(const std::string& which, int threads) {
  std::vector<Preset> out;
  const auto add = [&](const postfx::MethodInfo& m, const postfx::Preset& p) {
    postfx::DofSettings s;
    s = postfx::with_preset(s, m, p);
    s.threads = threads;
    // The bokeh scene's lens (dof eval's): 80 mm f/1.8 focused on the teapot at 2.35 m.
    s.coc.lens = {80.0f, 1.8f, 2.35f, 36.0f};
    out.push_back({p.name, s});
  };
  std::vector<std::string> names;
  for (std::size_t start = 0; which != "medium" && which != "all" && start <= which.size();) {
    const std::size_t comma = std::min(which.find(',', start), which.size());
    names.push_back(which.substr(start, comma - start));
    start = comma + 1;
  }
  for (const postfx::MethodInfo* m : postfx::methods()) {
    if (which == "medium") {
      const postfx::Preset* p = postfx::find_tier(*m, "medium");
      if (!p && !m->presets.empty()) p = &m->presets.front();
      if (p) add(*m, *p);
      continue;
    }
    for (const postfx::Preset& p : m->presets)
      if (which == "all" || std::find(names.begin(), names.end(), p.name) != names.end())
        add(*m, p);
  }
  if (out.empty() || (!names.empty() && out.size() != names.size())) {
    std::fprintf(stderr, "gl_bench: --presets %s: not all are registry presets\n", which.c_str());
    std::exit(2);
  }
  return out;
}

// Median over runs of each named pass's time.
double median_of(const std::vector<postfx::PassTimes>& runs, const std::string& pass) {
  std::vector<double> v;
  for (const postfx::PassTimes& t : runs) v.push_back(pass.empty() ? t.total_ms() : t.ms(pass));
  return median(v);
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::unique_ptr<glpath::Context> context;
  try {
    context = glpath::Context::headless();
  } catch (const glpath::GlUnavailable& e) {
    std::fprintf(stderr, "gl_bench: %s\n", e.what());
    return 1;
  }
  const std::string renderer_name = glpath::gl_renderer(), version = glpath::gl_version();
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = opt.threads > 0 ? opt.threads : static_cast<int>(hw);
  std::ostringstream md;
  md << "GL_RENDERER: " << renderer_name << "; GL_VERSION: " << version
     << "; CPU threads: " << threads << " of " << hw << "; " << opt.width << "x" << opt.height
     << "; median of " << opt.runs << " frames\n\n";

  // The frame: the bokeh scene from the software renderer.
  const engine::Scene scene = engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/bokeh.glb");
  engine::Camera camera = *scene.camera;
  const float aspect = static_cast<float>(opt.width) / static_cast<float>(opt.height);
  camera.yfov = 2.0f * std::atan(36.0f / aspect / (2.0f * 80.0f));
  engine::RenderSettings rs;
  rs.width = opt.width;
  rs.height = opt.height;
  engine::Frame frame;
  engine::Renderer(scene, threads).render(camera, rs, frame);
  const postfx::ConstRgbView color = frame.color();
  const postfx::ConstImageView depth = frame.depth_view();
  postfx::RgbImage out(opt.width, opt.height);

  md << "| method | pass | CPU " << postfx::to_string(postfx::best_target())
     << " ms | GL ms | GL / CPU |\n"
     << "|---|---|---|---|---|\n";
  std::ostringstream transfer;
  double worst_total_ratio = 1e30;
  for (const Preset& p : presets(opt.presets, opt.threads)) {
    postfx::DepthOfField cpu(p.settings);
    postfx_gl::GlDepthOfField gl(p.settings);
    std::vector<postfx::PassTimes> cpu_runs, gl_runs;
    std::vector<double> gl_wall, upload, download;
    for (int r = 0; r <= opt.runs; ++r) {
      postfx::PassTimes ct, gt;
      cpu.apply(color, depth, out.view(), &ct);
      auto t0 = std::chrono::steady_clock::now();
      gl.upload(color, depth);
      glFinish();
      const double up = ms_since(t0);
      t0 = std::chrono::steady_clock::now();
      gl.run_passes(&gt);
      const double wall = ms_since(t0);
      t0 = std::chrono::steady_clock::now();
      gl.download(out.view());
      const double down = ms_since(t0);
      if (r == 0) continue;  // warm-up: caches, and the GL driver's shader compilation
      cpu_runs.push_back(ct);
      gl_runs.push_back(gt);
      gl_wall.push_back(wall);
      upload.push_back(up);
      download.push_back(down);
    }
    for (const std::string& pass : cpu.pass_names()) {
      const double cm = median_of(cpu_runs, pass), gm = median_of(gl_runs, pass);
      char row[200];
      std::snprintf(row, sizeof row, "| %s | %s | %.2f | %.2f | %.1fx |\n", p.name.c_str(),
                    pass.c_str(), cm, gm, cm > 0 ? gm / cm : 0.0);
      md << row;
    }
    const double cm = median_of(cpu_runs, ""), gm = median_of(gl_runs, "");
    char tot[200];
    std::snprintf(tot, sizeof tot, "| **%s** | **total** | **%.2f** | **%.2f** | **%.1fx** |\n",
                  p.name.c_str(), cm, gm, gm / cm);
    md << tot;
    worst_total_ratio = std::min(worst_total_ratio, gm / cm);
    char line[200];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f | %.2f |\n", p.name.c_str(),
                  median(gl_wall), median(upload), median(download));
    transfer << line;
  }
  char verdict[200];
  std::snprintf(verdict, sizeof verdict,
                "\nSmallest GL / CPU ratio of the whole post-FX: %.1fx (target: >= 10x on "
                "llvmpipe): %s\n\n",
                worst_total_ratio, worst_total_ratio >= 10.0 ? "met" : "not met");
  md << verdict;
  md << "GL path outside the passes (wall clock): the passes with glFinish, the upload and the "
        "read-back of the frame:\n\n| method | passes, wall ms | upload ms | read-back ms |\n"
        "|---|---|---|---|\n"
     << transfer.str() << "\n";

  // The renderer: the four scenes, lit, from their cameras.
  md << "| scene | CPU setup + raster + light ms | GL G-buffer + light ms | GL / CPU |\n"
     << "|---|---|---|---|\n";
  for (const char* name : {"teapots", "bokeh", "atrium", "fence"}) {
    const engine::Scene s = engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/" + name + ".glb");
    engine::Renderer cpu(s, threads);
    engine_gl::GlRenderer gl(s);
    std::vector<double> c, g;
    engine::Frame f;
    for (int r = 0; r <= opt.runs; ++r) {
      cpu.render(*s.camera, rs, f);
      engine_gl::GlRenderTimes t;
      gl.render(*s.camera, rs, f, &t);
      if (r == 0) continue;
      const auto& st = cpu.stats();
      c.push_back(st.setup_ms + st.raster_ms + st.light_ms);
      g.push_back(t.gbuffer_ms + t.light_ms);
    }
    char row[160];
    std::snprintf(row, sizeof row, "| %s | %.2f | %.2f | %.1fx |\n", name, median(c), median(g),
                  median(g) / median(c));
    md << row;
  }
  std::fputs(md.str().c_str(), stdout);
  if (!opt.out.empty()) std::ofstream(opt.out) << md.str();
  return 0;
}
