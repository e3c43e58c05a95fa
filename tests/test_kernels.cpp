// Kernels against published numbers, and the bokeh they make: disc size, edge, halo.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "postfx/dof.h"
#include "postfx/kernels.h"
#include "test_util.h"

using namespace postfx;

TEST(CircularKernel, EverySetSumsToOneIn2D) {
  for (int c = 1; c <= 6; ++c)
    for (int r : {2, 8, 17}) {
      const CircularKernel k = make_circular_kernel(c, r);
      double sum = 0;
      for (double v : circular_kernel_2d(k)) sum += v;
      EXPECT_NEAR(sum, 1.0, 1e-5) << c << " components, radius " << r;
    }
}

// The data file's header publishes the ripple of each set measured the same way.
TEST(CircularKernel, RippleMatchesPublishedFiguresAndFallsWithComponents) {
  const double published[7] = {0, 0.112, 0.052, 0.018, 0.0078, 0.0029, 0.0013};
  double last_ripple = 1e9, last_error = 1e9;
  for (int c = 1; c <= 6; ++c) {
    const KernelQuality q = measure_circular_quality(c);
    EXPECT_NEAR(q.ripple, published[c], 0.1 * published[c] + 0.001) << c << " components";
    EXPECT_LT(q.ripple, last_ripple) << c;
    EXPECT_LT(q.disc_error, last_error) << c;
    last_ripple = q.ripple;
    last_error = q.disc_error;
  }
}

TEST(CircularKernel, NiemitaloYWeightsGiveTheSameResultAsComplexMultiply) {
  const CircularKernel k = make_circular_kernel(3, 8);
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < k.weights[c].size(); ++i) {
      const std::complex<float> g(0.7f, -0.3f);
      const std::complex<float> p = k.weights[c][i] * g;
      const float full = k.coeffs[c].A * p.real() + k.coeffs[c].B * p.imag();
      const float cheap = g.real() * k.y_weight_re[c][i] + g.imag() * k.y_weight_im[c][i];
      EXPECT_NEAR(cheap, full, 1e-5f * (1 + std::abs(full)));
    }
}

TEST(PoissonDisc, PointsAreDeterministicInsideTheDiscAndSpreadOut) {
  for (int n : {12, 16, 32, 64}) {
    const PoissonDisc a = make_poisson_disc(n), b = make_poisson_disc(n);
    ASSERT_EQ(static_cast<int>(a.points.size()), n);
    float max_r = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(a.points[i].x, b.points[i].x);
      EXPECT_EQ(a.points[i].y, b.points[i].y);
      const float r = std::hypot(a.points[i].x, a.points[i].y);
      EXPECT_LE(r, 1.0f);
      max_r = std::max(max_r, r);
      for (int j = 0; j < i; ++j)
        EXPECT_GE(std::hypot(a.points[i].x - a.points[j].x, a.points[i].y - a.points[j].y),
                  a.min_distance * 0.9999f);
    }
    // Not a clump: at least half the hexagonal-packing spacing, and reaching the rim.
    EXPECT_GT(a.min_distance, 0.5 * std::sqrt(2 * std::numbers::pi / (std::sqrt(3.0) * n)));
    EXPECT_GT(max_r, 0.85f);
  }
}

namespace {

// A single bright quarter-res pixel (a 2x2 full-res block) on black, with a constant CoC.
struct PointLight {
  static constexpr int kW = 128, kH = 128;
  RgbImage color{kW, kH};
  Plane depth = testutil::constant_plane(kW, kH, std::numeric_limits<float>::infinity());
  PointLight() {
    for (int y = 64; y < 66; ++y)
      for (int x = 64; x < 66; ++x)
        for (auto& p : color.c) p.at(x, y) = 1000.0f;
  }
};

struct Disc {
  double r_half;  // radius where the disc falls to half its plateau (area-equivalent)
  double r_10, r_90;
  double r_moment;  // sqrt(2 <d^2>): the radius of a uniform disc with the same spread
};

// Radii of the blurred quarter-res image around the light at quarter-res (32, 32).
Disc measure_disc(ConstImageView v) {
  double plateau = 0;
  int n = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      if (std::hypot(x - 32.0, y - 32.0) <= 2.5) {
        plateau += v.at(x, y);
        ++n;
      }
    }
  plateau /= n;
  auto area_radius = [&](double level) {
    int count = 0;
    for (int y = 0; y < v.height; ++y)
      for (int x = 0; x < v.width; ++x) count += v.at(x, y) > level;
    return std::sqrt(count / std::numbers::pi);
  };
  double energy = 0, moment = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      energy += v.at(x, y);
      moment += v.at(x, y) * ((x - 32.0) * (x - 32.0) + (y - 32.0) * (y - 32.0));
    }
  return {area_radius(0.5 * plateau), area_radius(0.1 * plateau), area_radius(0.9 * plateau),
          std::sqrt(2 * moment / energy)};
}

Disc blur_point(const std::string& m, float coc_px, int components = 2) {
  PointLight scene;
  DofSettings s;
  s.method = m;
  if (s.method == "circular") s.params["components"] = components;
  s.coc.lens = ThinLens{50, 1, 5, 36};
  // Pick the f-number so a point at infinity has exactly coc_px.
  s.coc.lens.f_number =
      static_cast<float>(0.05 * 0.05 / (5 - 0.05) / 0.036 * PointLight::kW / coc_px);
  DepthOfField dof(s);
  RgbImage out(PointLight::kW, PointLight::kH);
  testutil::run_passes(dof, scene.color.view(), scene.depth.view(), out.view());
  return measure_disc(dof.blurred().c[1]);
}

}  // namespace

TEST(Bokeh, CircularDiscRadiusMatchesTheCoc) {
  for (float coc : {24.0f, 32.0f})
    for (int c : {1, 2, 4}) {
      const Disc d = blur_point("circular", coc, c);
      EXPECT_NEAR(d.r_half, coc / 4, 1.0) << "CoC " << coc << ", " << c << " components";
      EXPECT_NEAR(d.r_moment, coc / 4, 1.0) << "CoC " << coc << ", " << c << " components";
    }
}

TEST(Bokeh, PoissonDiscRadiusMatchesTheCoc) {
  for (float coc : {24.0f, 32.0f}) {
    const Disc d = blur_point("poisson", coc);
    EXPECT_NEAR(d.r_moment, coc / 4, 1.0) << "CoC " << coc;
  }
}

TEST(Bokeh, GaussianEdgeIsSofterThanCircular) {
  const Disc circ = blur_point("circular", 32.0f);
  const Disc gauss = blur_point("gaussian", 32.0f);
  const double circ_edge = circ.r_10 - circ.r_90, gauss_edge = gauss.r_10 - gauss.r_90;
  EXPECT_GT(gauss_edge, 1.5 * circ_edge)
      << "circular edge " << circ_edge << " px, gaussian " << gauss_edge;
}

// A far highlight (40 m) in front of the sky: both blurred, the light slightly less. The
// halo fix must not mistake the light for sharp foreground and drop its energy.
TEST(Bokeh, PoissonHaloFixKeepsTheEnergyOfABlurredHighlight) {
  PointLight scene;
  for (int y = 64; y < 66; ++y)
    for (int x = 64; x < 66; ++x) scene.depth.at(x, y) = 40.0f;
  auto energy = [&](bool depth_aware) {
    DofSettings s;
    s.method = "poisson";
    s.params["halo-fix"] = depth_aware ? 1 : 0;
    s.coc.lens = ThinLens{50, 1, 5, 36};
    s.coc.lens.f_number =
        static_cast<float>(0.05 * 0.05 / (5 - 0.05) / 0.036 * PointLight::kW / 32.0);
    DepthOfField dof(s);
    RgbImage out(PointLight::kW, PointLight::kH);
    dof.apply(scene.color.view(), scene.depth.view(), out.view());
    return testutil::mean(out.c[0].view());
  };
  const double input = testutil::mean(scene.color.c[0].view());
  EXPECT_NEAR(energy(false) / input, 1.0, 0.1);
  // Some loss remains by design: the light's own disc (radius 7) is smaller than the sky's
  // gather disc (radius 8), and the light weighs 7 against the sky's 8. A plain "in front
  // weighs 1" rule kept under 30 % here.
  EXPECT_GT(energy(true) / input, 0.7);
}

// A sharp bright square in focus in front of a dark, strongly blurred background. Without
// the depth-aware weights the square's light smears onto the background around it.
TEST(Bokeh, PoissonHaloFixReducesBleedingOntoTheBackground) {
  const int w = 160, h = 160;
  RgbImage color(w, h);
  Plane depth = testutil::constant_plane(w, h, std::numeric_limits<float>::infinity());
  const float focus = 5.0f;
  for (int y = 60; y < 100; ++y)
    for (int x = 60; x < 100; ++x) {
      depth.at(x, y) = focus;
      for (auto& p : color.c) p.at(x, y) = 10.0f;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (depth.at(x, y) != focus)
        for (auto& p : color.c) p.at(x, y) = 0.1f;
  auto bleed = [&](bool depth_aware) {
    DofSettings s;
    s.method = "poisson";
    s.params["halo-fix"] = depth_aware ? 1 : 0;
    s.coc.model = CocModelKind::FocalRange;  // background at full blur, square sharp
    s.coc.lens.focus_m = focus;
    s.coc.focal_range_m = 1.0f;
    s.coc.max_coc_px = 32;
    DepthOfField dof(s);
    RgbImage out(w, h);
    dof.apply(color.view(), depth.view(), out.view());
    // Background band 2..12 px outside the square's edges.
    double excess = 0;
    int n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int dx = std::max({60 - x, x - 99, 0}), dy = std::max({60 - y, y - 99, 0});
        const int dist = std::max(dx, dy);
        if (dist >= 2 && dist <= 12) {
          excess += out.c[0].at(x, y) - 0.1;
          ++n;
        }
      }
    return excess / n;
  };
  const double plain = bleed(false), fixed = bleed(true);
  EXPECT_GT(plain, 0.2) << "the test scene should show a halo without the fix";
  EXPECT_LT(fixed, 0.5 * plain) << "bleeding with fix " << fixed << ", without " << plain;
}
