// The GL renderer against the software renderer on the project's scenes: depth and unlit
// colour agree except along silhouettes, where rasterisers may differ by a pixel; there the
// difference is bounded and reported. The lit frame is compared as well.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "base/srgb.h"
#include "engine/renderer.h"
#include "engine/scene.h"
#include "engine_gl/renderer_gl.h"
#include "gl_test_context.h"

namespace {

double srgb(float linear) {
  const double v = std::clamp(static_cast<double>(linear), 0.0, 1.0);
  return base::linear_to_srgb(v);
}

// Pixels within `radius` of a silhouette of the software frame: where sky meets geometry, or
// where 1/depth, which is linear in screen space across any plane, bends by more than 2 %
// between neighbours (a step to another surface; curved surfaces bend far less per pixel).
std::vector<bool> silhouette_mask(const engine::Frame& f, int radius) {
  const int w = f.width(), h = f.height();
  auto q = [&](int x, int y) {
    const float d = f.depth()[std::clamp(y, 0, h - 1) * f.stride() + std::clamp(x, 0, w - 1)];
    return std::isinf(d) ? 0.0f : 1.0f / d;
  };
  std::vector<bool> edge(static_cast<std::size_t>(w) * h, false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float c = q(x, y);
      bool e = false;
      const int steps[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
      for (const auto& s : steps) {
        const float a = q(x - s[0], y - s[1]), b = q(x + s[0], y + s[1]);
        if ((a == 0.0f) != (c == 0.0f) || (b == 0.0f) != (c == 0.0f))
          e = true;
        else if (c > 0.0f && std::abs(a - 2.0f * c + b) > 0.02f * c)
          e = true;
      }
      edge[static_cast<std::size_t>(y) * w + x] = e;
    }
  std::vector<bool> grown = edge;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (edge[static_cast<std::size_t>(y) * w + x])
        for (int dy = -radius; dy <= radius; ++dy)
          for (int dx = -radius; dx <= radius; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx >= 0 && ny >= 0 && nx < w && ny < h)
              grown[static_cast<std::size_t>(ny) * w + nx] = true;
          }
  return grown;
}

struct Comparison {
  double silhouette_fraction = 0;  // of the image
  double depth_within = 0;         // interior pixels with depth within 0.1 % (sky: both sky)
  double colour_within = 0;        // interior pixels within 2/255 (sRGB) in every channel
  double colour_within8 = 0;       // interior pixels within 8/255
  double interior_max = 0;         // largest interior sRGB difference, 0..1
  double interior_mean = 0;        // mean |sRGB difference| over interior pixels, 0..1
  double silhouette_differ = 0;    // silhouette pixels off by more than 2/255
  double silhouette_mean = 0;      // mean |sRGB difference| over silhouette pixels, 0..1
};

Comparison compare(const engine::Frame& sw, const engine::Frame& gl) {
  const int w = sw.width(), h = sw.height();
  const std::vector<bool> mask = silhouette_mask(sw, 1);
  Comparison c;
  long interior = 0, sil = 0, depth_ok = 0, colour_ok = 0, colour_ok8 = 0, sil_differ = 0;
  double interior_sum = 0, sil_sum = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::ptrdiff_t o = y * sw.stride() + x;
      double worst = 0, sum = 0;
      for (int ch = 0; ch < 3; ++ch) {
        const double d = std::abs(srgb(sw.plane(ch)[o]) - srgb(gl.plane(ch)[o]));
        worst = std::max(worst, d);
        sum += d / 3.0;
      }
      const float ds = sw.depth()[o], dg = gl.depth()[o];
      if (mask[static_cast<std::size_t>(y) * w + x]) {
        ++sil;
        sil_sum += sum;
        if (worst > 2.0 / 255.0) ++sil_differ;
        continue;
      }
      ++interior;
      interior_sum += sum;
      const bool depth_match = std::isinf(ds) ? std::isinf(dg) : std::abs(dg - ds) <= 1e-3f * ds;
      depth_ok += depth_match ? 1 : 0;
      colour_ok += worst <= 2.0 / 255.0 ? 1 : 0;
      colour_ok8 += worst <= 8.0 / 255.0 ? 1 : 0;
      c.interior_max = std::max(c.interior_max, worst);
    }
  c.silhouette_fraction = static_cast<double>(sil) / (static_cast<double>(w) * h);
  c.depth_within = static_cast<double>(depth_ok) / std::max(1L, interior);
  c.colour_within = static_cast<double>(colour_ok) / std::max(1L, interior);
  c.colour_within8 = static_cast<double>(colour_ok8) / std::max(1L, interior);
  c.interior_mean = interior_sum / std::max(1L, interior);
  c.silhouette_differ = static_cast<double>(sil_differ) / std::max(1L, sil);
  c.silhouette_mean = sil_sum / std::max(1L, sil);
  return c;
}

void report(const std::string& what, const Comparison& c) {
  std::printf(
      "%-16s silhouettes %5.2f %% of the image | interior: depth within 0.1 %% %.4f %%, "
      "colour within 2/255 %.3f %%, within 8/255 %.3f %%, mean %.3f/255, max %.0f/255 | "
      "silhouettes: %.2f %% differ, mean "
      "%.2f/255\n",
      what.c_str(), 100 * c.silhouette_fraction, 100 * c.depth_within, 100 * c.colour_within,
      100 * c.colour_within8, 255 * c.interior_mean, 255 * c.interior_max,
      100 * c.silhouette_differ, 255 * c.silhouette_mean);
}

engine::Scene load(const char* name) {
  return engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/" + name + ".glb");
}

// The bounds, from the measured differences (README, "The GL path"): off silhouettes the
// colour differs only where GL's trilinear filter picks another mip level than the software
// renderer's analytic footprint (quads of 2x2 pixels against per-pixel derivatives); along
// silhouettes both rasterisers sample pixel centres with the top-left rule, so few differ.
void expect_close(const Comparison& c) {
  EXPECT_LE(c.silhouette_fraction, 0.7);  // enough interior left to judge
  EXPECT_GE(c.colour_within8, 0.998);
  EXPECT_LE(c.interior_mean, 1.0 / 255.0);
  EXPECT_LE(c.silhouette_differ, 0.10);
  EXPECT_LE(c.silhouette_mean, 2.0 / 255.0);
}

class GlRendererScenes : public ::testing::TestWithParam<const char*> {};

TEST_P(GlRendererScenes, DepthAndUnlitColourMatchTheSoftwareRendererOffSilhouettes) {
  REQUIRE_GL_CONTEXT();
  const engine::Scene scene = load(GetParam());
  ASSERT_TRUE(scene.camera.has_value());
  engine::RenderSettings rs;
  rs.width = 480;
  rs.height = 270;
  rs.shading = engine::Shading::Unlit;
  engine::Renderer software(scene, 1);
  engine_gl::GlRenderer gl(scene);
  engine::Frame sw_frame, gl_frame;
  software.render(*scene.camera, rs, sw_frame);
  gl.render(*scene.camera, rs, gl_frame);
  const Comparison unlit = compare(sw_frame, gl_frame);
  report(std::string(GetParam()) + " unlit", unlit);
  expect_close(unlit);
  // Off the silhouettes the depth is the same plane equation on both rasterisers.
  EXPECT_GE(unlit.depth_within, 0.999);

  rs.shading = engine::Shading::Lit;
  software.render(*scene.camera, rs, sw_frame);
  gl.render(*scene.camera, rs, gl_frame);
  const Comparison lit = compare(sw_frame, gl_frame);
  report(std::string(GetParam()) + " lit", lit);
  expect_close(lit);

  // The comparison sees a wrong frame: the GL camera moved by 2 cm fails it.
  engine::Camera moved = *scene.camera;
  moved.position.x += 0.02f;
  gl.render(moved, rs, gl_frame);
  EXPECT_LT(compare(sw_frame, gl_frame).depth_within, 0.999);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlRendererScenes,
                         ::testing::Values("teapots", "bokeh", "atrium", "fence"));

}  // namespace
