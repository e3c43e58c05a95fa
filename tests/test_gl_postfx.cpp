// The GL path of postfx against the CPU SIMD path: every method, on generated frames and on
// the project's scenes, pass by pass and after tone mapping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "base/srgb.h"
#include "engine/renderer.h"
#include "engine/scene.h"
#include "engine_gl/renderer_gl.h"
#include "gl_test_context.h"
#include "glpath/context.h"
#include "postfx/dof.h"
#include "postfx_gl/dof_gl.h"
#include "test_util.h"

namespace {

using postfx::ConstImageView;
using postfx::ConstRgbView;
using postfx::DofSettings;
using postfx::Plane;
using postfx::RgbImage;

// The agreement the GL path must reach, after exposure 1, clamp and sRGB encoding:
// 99.9 % of pixels within 1/255 in every channel, and none off by more than 8/255.
constexpr double kWithinOneFraction = 0.999;
constexpr double kMaxSrgbDifference = 8.0 / 255.0;

double srgb(float linear) {
  const double v = std::clamp(static_cast<double>(linear), 0.0, 1.0);
  return base::linear_to_srgb(v);
}

struct Agreement {
  double within_one = 0;  // fraction of pixels whose channels are all within 1/255
  double max_diff = 0;    // largest sRGB difference, 0..1
};

Agreement compare_tone_mapped(const ConstRgbView& a, const ConstRgbView& b) {
  const int w = a.width(), h = a.height();
  long within = 0;
  Agreement out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double worst = 0;
      for (int ch = 0; ch < 3; ++ch)
        worst = std::max(worst, std::abs(srgb(a.c[ch].at(x, y)) - srgb(b.c[ch].at(x, y))));
      // 1/255 with a hair of slack for values that land on either side of a code's edge.
      if (worst <= 1.0 / 255.0 + 1e-9) ++within;
      out.max_diff = std::max(out.max_diff, worst);
    }
  out.within_one = static_cast<double>(within) / (static_cast<double>(w) * h);
  return out;
}

// Largest |a - b| relative to max(1, |a|): for linear HDR values and CoCs in pixels.
double max_relative_diff(ConstImageView a, ConstImageView b) {
  double m = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const double d = std::abs(static_cast<double>(a.at(x, y)) - b.at(x, y));
      m = std::max(m, d / std::max(1.0, std::abs(static_cast<double>(a.at(x, y)))));
    }
  return m;
}

struct Frame {
  RgbImage color;
  Plane depth;
};

// HDR colour with edges, a few bright highlights far away and depth from 0.3 m to the sky.
Frame generated_frame(int w, int h, unsigned seed) {
  Frame f{RgbImage(w, h), Plane(w, h)};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool near_square = x > w / 5 && x < w / 2 && y > h / 4 && y < 3 * h / 4;
      const bool sky = y < h / 6;
      float depth = near_square ? 0.6f + 0.1f * u(rng) : 2.0f + 20.0f * y / h + u(rng);
      if (sky) depth = std::numeric_limits<float>::infinity();
      f.depth.at(x, y) = depth;
      for (int ch = 0; ch < 3; ++ch) {
        float v = 0.2f + 0.6f * u(rng) * ((x / 7 + y / 5 + ch) % 3 == 0 ? 1.0f : 0.3f);
        if (u(rng) < 0.004f) v = 20.0f + 60.0f * u(rng);  // a highlight
        f.color.c[ch].at(x, y) = v;
      }
    }
  return f;
}

struct Preset {
  std::string name;
  DofSettings settings;
};

std::vector<Preset> every_method() {
  std::vector<Preset> out;
  auto add = [&](std::string name, auto edit) {
    DofSettings s;
    s.coc.lens = {50.0f, 1.4f, 5.0f, 36.0f};
    s.target = postfx::Target::Best;
    s.threads = 1;
    edit(s);
    out.push_back({std::move(name), s});
  };
  // Every registered preset of every method, so a new method is compared without a new line.
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::Preset& p : m->presets)
      add(p.name, [&](DofSettings& s) { s = postfx::with_preset(s, *m, p); });
  // Each method that shapes its discs, through 5 blades turned and squeezed, near discs turned,
  // and cut towards the corners (cat-eye) where it offers that.
  for (const postfx::MethodInfo* m : postfx::methods())
    if (m->shapes_aperture)
      add(m->name + "_5_blades", [&](DofSettings& s) {
        s.method = m->name;
        s.coc.lens.aperture = {5, 20.0f, 1.25f};
        if (postfx::find_param(*m, "lens-inversion")) s.params["lens-inversion"] = 1;
        if (postfx::find_param(*m, "cat-eye")) s.params["cat-eye"] = 50;
      });
  add("circular2_focal_range", [](DofSettings& s) {
    s.method = "circular";
    s.coc.model = postfx::CocModelKind::FocalRange;
    s.coc.focal_range_m = 3.0f;
    s.coc.max_coc_px = 24.0f;
  });
  return out;
}

struct Compared {
  Agreement final_image;
  double coc = 0, half = 0, blurred = 0;  // max relative differences of the intermediates
};

Compared compare_paths(const DofSettings& settings, const ConstRgbView& color,
                       ConstImageView depth) {
  const int w = color.width(), h = color.height(), hw = (w + 1) / 2, hh = (h + 1) / 2;
  postfx::DepthOfField cpu(settings);
  RgbImage cpu_out(w, h), cpu_passes_out(w, h);
  cpu.apply(color, depth, cpu_out.view());
  // apply() of a method that streams keeps no quarter-res image: the passes one by one make
  // the intermediates compared below, and the same output.
  testutil::run_passes(cpu, color, depth, cpu_passes_out.view());
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_EQ(testutil::max_abs_diff(cpu_out.c[ch].view(), cpu_passes_out.c[ch].view()), 0.0);

  postfx_gl::GlDepthOfField gl(settings);
  RgbImage gl_out(w, h), gl_half(hw, hh), gl_blurred(hw, hh);
  Plane gl_coc(w, h), gl_half_coc(hw, hh);
  postfx::PassTimes times;
  gl.apply(color, depth, gl_out.view(), &times);
  gl.read_coc(gl_coc.view());
  gl.read_half(gl_half.view(), gl_half_coc.view());
  gl.read_blurred(gl_blurred.view());

  Compared c;
  c.final_image = compare_tone_mapped(cpu_out.view(), gl_out.view());
  // The CPU chain keeps a full-res CoC only for the methods that read one; coc_map() is the
  // same CoC pass.
  Plane cpu_coc(w, h);
  postfx::coc_map(settings.coc, depth, cpu_coc.view());
  c.coc = max_relative_diff(cpu_coc.view(), gl_coc.view());
  c.half = max_relative_diff(cpu.half_coc(), gl_half_coc.view());
  // Compare the blur outputs and the CoC (the quarter-res colour is the downsample's, which
  // the blur outputs depend on).
  for (int ch = 0; ch < 3; ++ch)
    c.blurred =
        std::max(c.blurred, max_relative_diff(cpu.blurred().c[ch], gl_blurred.c[ch].view()));
  EXPECT_GE(times.total_ms(), 0.0);
  EXPECT_EQ(times.passes.size(), cpu.pass_names().size());
  EXPECT_EQ(gl.pass_names(), cpu.pass_names());
  return c;
}

void expect_agreement(const std::string& what, const Compared& c) {
  std::printf(
      "%-36s within 1/255: %.4f %%, max %.2f/255; max rel diff coc %.2e, half coc %.2e, "
      "blurred %.2e\n",
      what.c_str(), 100.0 * c.final_image.within_one, 255.0 * c.final_image.max_diff, c.coc, c.half,
      c.blurred);
  EXPECT_GE(c.final_image.within_one, kWithinOneFraction) << what;
  EXPECT_LE(c.final_image.max_diff, kMaxSrgbDifference) << what;
  // The CoC is the same few float operations on both paths.
  EXPECT_LE(c.coc, 1e-5) << what;
  EXPECT_LE(c.half, 1e-5) << what;
  // Blurred HDR values: the GPU's exp/cos and fused multiply-adds differ in the last bits.
  EXPECT_LE(c.blurred, 2e-3) << what;
}

TEST(GlPostfx, EveryMethodMatchesTheSimdPathOnAGeneratedFrame) {
  REQUIRE_GL_CONTEXT();
  std::printf("GL_RENDERER: %s\n", glpath::gl_renderer().c_str());
  // Odd sizes: the downsample's clamped last row and column, partial work groups.
  const Frame f = generated_frame(203, 117, 7);
  for (const Preset& p : every_method())
    expect_agreement(p.name, compare_paths(p.settings, f.color.view(), f.depth.view()));
}

// A wrong pass must show: feeding the GL path another lens than the CPU's breaks agreement.
TEST(GlPostfx, ADifferentFocusIsDetected) {
  REQUIRE_GL_CONTEXT();
  const Frame f = generated_frame(96, 64, 3);
  DofSettings s = every_method().front().settings;
  postfx::DepthOfField cpu(s);
  RgbImage cpu_out(96, 64), gl_out(96, 64);
  cpu.apply(f.color.view(), f.depth.view(), cpu_out.view());
  s.coc.lens.focus_m = 2.0f;
  postfx_gl::GlDepthOfField gl(s);
  gl.apply(f.color.view(), f.depth.view(), gl_out.view());
  EXPECT_LT(compare_tone_mapped(cpu_out.view(), gl_out.view()).within_one, kWithinOneFraction);
  // set_coc brings it back to the CPU's lens.
  s.coc.lens.focus_m = 5.0f;
  gl.set_coc(s.coc);
  gl.apply(f.color.view(), f.depth.view(), gl_out.view());
  EXPECT_GE(compare_tone_mapped(cpu_out.view(), gl_out.view()).within_one, kWithinOneFraction);
}

// Each scene with its lens (as dof eval and scripts/run.sh use them), rendered by the
// software renderer at 320x180.
TEST(GlPostfx, EveryMethodMatchesTheSimdPathOnTheScenes) {
  REQUIRE_GL_CONTEXT();
  struct SceneLens {
    const char* name;
    base::ThinLens lens;  // on the default 36 mm sensor
  };
  const SceneLens scenes[] = {{"teapots", {35.0f, 1.4f, 4.0f}},
                              {"bokeh", {80.0f, 1.8f, 2.35f}},
                              {"atrium", {24.0f, 1.4f, 3.0f}},
                              {"fence", {35.0f, 1.4f, 5.0f}}};
  const int w = 320, h = 180;
  for (const SceneLens& sl : scenes) {
    const engine::Scene scene =
        engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/" + sl.name + ".glb");
    ASSERT_TRUE(scene.camera.has_value());
    engine::Camera camera = *scene.camera;
    camera.yfov = 2.0f * std::atan(sl.lens.sensor_width_mm / (static_cast<float>(w) / h) /
                                   (2.0f * sl.lens.focal_length_mm));
    engine::RenderSettings rs;
    rs.width = w;
    rs.height = h;
    engine::Renderer renderer(scene, 1);
    engine::Frame frame;
    renderer.render(camera, rs, frame);
    const ConstRgbView color = frame.color();
    for (Preset p : every_method()) {
      if (p.settings.coc.model != postfx::CocModelKind::ThinLens) continue;
      p.settings.coc.lens = sl.lens;
      expect_agreement(std::string(sl.name) + "/" + p.name,
                       compare_paths(p.settings, color, frame.depth_view()));
    }
  }
}

}  // namespace

namespace {

// The GL renderer's textures go into the GL depth of field without a read-back: the output
// must equal the read-back path's (the same floats reach the passes either way), and the
// depth read alone must equal the whole frame's depth plane.
TEST(GlPostfx, TheRenderersTexturesChainIntoTheDepthOfFieldWithoutARoundTrip) {
  REQUIRE_GL_CONTEXT();
  const engine::Scene scene = engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/teapots.glb");
  ASSERT_TRUE(scene.camera.has_value());
  engine::RenderSettings rs;
  rs.width = 240;
  rs.height = 136;
  engine_gl::GlRenderer renderer(scene);
  DofSettings s;
  s.coc.lens = {35.0f, 1.4f, 4.0f, 36.0f};
  postfx_gl::GlDepthOfField dof(s);

  engine::Frame frame;
  renderer.render(*scene.camera, rs, frame);
  RgbImage round_trip(rs.width, rs.height), chained(rs.width, rs.height);
  dof.apply(frame.color(), frame.depth_view(), round_trip.view());

  renderer.render_to_textures(*scene.camera, rs);
  dof.use_textures(renderer.color_texture(), renderer.depth_texture(), rs.width, rs.height);
  dof.run_passes();
  dof.download(chained.view());
  engine::Frame depth_only;
  renderer.read_depth(depth_only);

  std::size_t differ = 0, depth_differ = 0;
  for (int y = 0; y < rs.height; ++y)
    for (int x = 0; x < rs.width; ++x) {
      for (int ch = 0; ch < 3; ++ch) differ += round_trip.c[ch].at(x, y) != chained.c[ch].at(x, y);
      depth_differ += frame.depth_view().at(x, y) != depth_only.depth_view().at(x, y);
    }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(depth_differ, 0u);
}

}  // namespace
