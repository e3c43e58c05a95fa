// The layered method against the thin-lens geometry it claims: a blurred foreground's
// coverage, no halo of a sharp subject into the blurred background, a near edge as soft as its
// CoC, and the identities every method keeps (CoC 0, thread count, targets).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "postfx/dof.h"
#include "test_util.h"

using namespace postfx;

namespace {

constexpr int kW = 256, kH = 128;

// A lens whose CoC at infinity is `coc_px` wide at kW pixels, focused at `focus_m`.
ThinLens lens_for(float coc_px, float focus_m) {
  ThinLens l;
  l.focal_length_mm = 50;
  l.focus_m = focus_m;
  l.sensor_width_mm = 36;
  const double f = 0.05;
  l.f_number = static_cast<float>(f * f / focus_m / 0.036 * kW / coc_px);
  return l;
}

// The depth at which this lens's signed CoC is `coc_px`.
float depth_for_coc(const ThinLens& l, float coc_px) {
  const float scale = thin_lens_scale_px(l, kW);
  return l.focus_m / (1.0f - coc_px / scale);
}

struct Scene {
  RgbImage color{kW, kH};
  Plane depth{kW, kH};
};

Scene make_scene(const std::function<void(int x, int y, float rgb[3], float& depth)>& at) {
  Scene s;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      float rgb[3] = {0, 0, 0};
      float d = 1;
      at(x, y, rgb, d);
      for (int c = 0; c < 3; ++c) s.color.c[c].at(x, y) = rgb[c];
      s.depth.at(x, y) = d;
    }
  return s;
}

RgbImage apply(const Scene& s, const ThinLens& lens, Target target = Target::Best, int threads = 2,
               const std::string& method = "layered") {
  DofSettings settings;
  settings.method = method;
  settings.coc.lens = lens;
  settings.coc.max_coc_px = 64;
  settings.target = target;
  settings.threads = threads;
  DepthOfField dof(settings);
  RgbImage out(kW, kH);
  dof.apply(s.color.view(), s.depth.view(), out.view());
  return out;
}

// Fraction of a disc of radius r covered by a strip of half-width a through its centre.
double strip_fraction(double a, double r) {
  if (a >= r) return 1.0;
  return 2.0 * (a * std::sqrt(r * r - a * a) + r * r * std::asin(a / r)) /
         (3.14159265358979 * r * r);
}

// Fraction of a disc of radius r beyond a chord at signed distance t from its centre
// (t = -r: all of it, t = r: none): the edge profile of a blurred half-plane.
double edge_fraction(double t, double r) {
  if (t <= -r) return 1.0;
  if (t >= r) return 0.0;
  const double segment = r * r * std::acos(t / r) - t * std::sqrt(r * r - t * t);
  return segment / (3.14159265358979 * r * r);
}

// An in-focus wall at 5 m, its colour from wall(x, y, rgb), behind a red bar at a CoC of
// bar_coc px (negative: near) down the frame's middle, within half_width px of its centre line.
template <class Wall>
Scene red_bar_before_wall(const ThinLens& lens, float half_width, float bar_coc, Wall wall) {
  const float bar_depth = depth_for_coc(lens, bar_coc);
  return make_scene([&](int x, int y, float rgb[3], float& d) {
    d = 5.0f;
    wall(x, y, rgb);
    if (std::abs(x + 0.5f - kW / 2.0f) < half_width) {
      d = bar_depth;
      rgb[0] = 1.0f;
      rgb[1] = 0.0f;
      rgb[2] = 0.0f;
    }
  });
}

}  // namespace

// A red bar 6 px wide at a CoC of 24 px before an in-focus wall: the wall shows through with
// the opacity of the disc's area the bar covers (31.5 % at its centre line).
TEST(Layered, ThinNearBarHasTheThinLensOpacity) {
  const ThinLens lens = lens_for(16.0f, 5.0f);
  const Scene s = red_bar_before_wall(lens, 3.0f, -24.0f, [](int x, int y, float rgb[3]) {
    rgb[2] = 1.0f;
    rgb[1] = ((x / 2 + y / 2) & 1) ? 0.5f : 0.0f;  // the wall's fine texture
  });
  for (Target t : available_targets()) {
    const RgbImage out = apply(s, lens, t);
    const double expected = strip_fraction(3.0, 12.0);
    double red = 0;
    for (int y = 32; y < 96; ++y) red += out.c[0].at(kW / 2, y) + out.c[0].at(kW / 2 - 1, y);
    red /= 128;
    std::printf("%s: bar opacity %.3f, thin-lens %.3f\n", to_string(t), red, expected);
    EXPECT_NEAR(red, expected, 0.06) << to_string(t);
    // The wall beside the bar, within the bar's blur, is the wall seen through it.
    const double beside = out.c[2].at(kW / 2 + 7, 64);
    EXPECT_GT(beside, 0.6) << to_string(t);
    EXPECT_LT(beside, 1.0) << to_string(t);
    // And far from the bar it is the wall, sharp: its texture unchanged.
    for (int x = 20; x < 40; ++x)
      EXPECT_EQ(out.c[1].at(x, 64), s.color.c[1].at(x, 64)) << to_string(t) << " x " << x;
  }
}

// A red wire 4 px wide at a CoC of 24 px before an in-focus wall of one-pixel stripes: through
// the wire the wall shows its stripes, taken from the wall beside the wire, as the lens sees
// it past the wire. A fill from the quarter-res far layer averages the stripes away.
TEST(Layered, ThinNearWireShowsTheWallBehindItSharp) {
  const ThinLens lens = lens_for(16.0f, 5.0f);
  auto stripe = [](int y) { return (y & 1) ? 0.5f : 0.0f; };
  const Scene s = red_bar_before_wall(lens, 2.0f, -24.0f, [&](int, int y, float rgb[3]) {
    rgb[1] = stripe(y);
    rgb[2] = 0.25f;
  });
  for (Target t : available_targets()) {
    const RgbImage out = apply(s, lens, t);
    for (int x : {kW / 2 - 1, kW / 2}) {
      // The wire's opacity there is its red (the wall has none); the wall's share is the rest.
      double opacity = 0, lit = 0, dark = 0;
      for (int y = 32; y < 96; ++y) {
        opacity += out.c[0].at(x, y) / 64.0;
        (stripe(y) > 0 ? lit : dark) += out.c[1].at(x, y) / 32.0;
      }
      const double seen = (1.0 - opacity) * 0.5;  // the stripes' contrast behind a perfect fill
      std::printf("%s x %d: wire opacity %.3f, stripes' contrast %.3f of %.3f\n", to_string(t), x,
                  opacity, lit - dark, seen);
      EXPECT_GT(opacity, 0.1) << to_string(t);
      EXPECT_GT(lit - dark, 0.75 * seen) << to_string(t) << " x " << x;
      EXPECT_LT(lit - dark, 1.01 * seen) << to_string(t) << " x " << x;
    }
  }
}

// A sharp red square before a bright blurred blue wall: the wall's blur around the square
// holds no red (the square reaches only itself), where the seed's circular blur spreads it.
TEST(Layered, SharpSubjectLeavesNoHaloInTheBlurredBackground) {
  const ThinLens lens = lens_for(24.0f, 2.0f);
  const Scene s = make_scene([&](int x, int y, float rgb[3], float& d) {
    d = 40.0f;
    rgb[2] = 4.0f;
    if (std::abs(x - kW / 2) < 24 && std::abs(y - kH / 2) < 24) {
      d = 2.0f;
      rgb[0] = 1.0f;
      rgb[2] = 0.0f;
    }
  });
  auto halo = [&](const RgbImage& out) {
    double worst = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const int dx = std::abs(x - kW / 2) - 24, dy = std::abs(y - kH / 2) - 24;
        if (std::max(dx, dy) < 3 || std::max(dx, dy) > 16) continue;  // the wall near the square
        worst = std::max(worst, static_cast<double>(out.c[0].at(x, y)));
      }
    return worst;
  };
  const double layered = halo(apply(s, lens));
  const double circular = halo(apply(s, lens, Target::Best, 2, "circular"));
  std::printf("red in the blurred wall near the square: layered %.4f, circular %.4f\n", layered,
              circular);
  EXPECT_LT(layered, 0.02);
  EXPECT_GT(circular, 5 * layered + 0.05);  // the test can tell a halo
}

// A near red half-plane (CoC 16 px) over an in-focus background: its edge is the profile of
// a disc of its CoC, not a hard cut.
TEST(Layered, NearEdgeIsAsSoftAsItsCoc) {
  const ThinLens lens = lens_for(12.0f, 5.0f);
  const float near_depth = depth_for_coc(lens, -16.0f);
  const int edge = kW / 2;
  const Scene s = make_scene([&](int x, int, float rgb[3], float& d) {
    d = 5.0f;
    rgb[2] = 1.0f;
    if (x < edge) {
      d = near_depth;
      rgb[0] = 1.0f;
      rgb[2] = 0.0f;
    }
  });
  const RgbImage out = apply(s, lens);
  double worst = 0;
  for (int x = edge - 12; x < edge + 12; ++x) {
    const double expected = edge_fraction(x + 0.5 - edge, 8.0);
    const double got = out.c[0].at(x, kH / 2);
    worst = std::max(worst, std::abs(got - expected));
  }
  std::printf("near edge against the disc profile: largest difference %.3f\n", worst);
  EXPECT_LT(worst, 0.05);
  // Soft: the red falls over more than half the CoC, not in one pixel.
  EXPECT_GT(out.c[0].at(edge + 2, kH / 2), 0.1);
  EXPECT_LT(out.c[0].at(edge - 3, kH / 2), 0.95);
}

TEST(Layered, ZeroCocGivesTheInputBackExactly) {
  const RgbImage color = testutil::random_color(kW, kH, 3);
  Scene s;
  s.color = testutil::random_color(kW, kH, 3);
  s.depth = testutil::constant_plane(kW, kH, 5.0f);
  for (Target t : available_targets()) {
    const RgbImage out = apply(s, lens_for(20.0f, 5.0f), t);
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_EQ(testutil::max_abs_diff(out.c[ch].view(), color.c[ch].view()), 0.0) << to_string(t);
  }
}

TEST(Layered, OutputDoesNotDependOnTheThreadCountAndTargetsAgree) {
  const ThinLens lens = lens_for(20.0f, 3.0f);
  const Scene s = make_scene([&](int x, int y, float rgb[3], float& d) {
    d = 0.8f + 10.0f * x / kW + ((x / 19 + y / 13) % 3 == 0 ? -0.5f : 0.0f);
    rgb[0] = 0.2f + 0.8f * ((x * 7 + y * 3) % 11) / 10.0f;
    rgb[1] = (y % 9 == 0) ? 20.0f : 0.3f;
    rgb[2] = 0.5f;
  });
  const RgbImage reference = apply(s, lens, Target::Scalar, 1);
  for (Target t : available_targets())
    for (int threads : {1, 2, 7}) {
      const RgbImage out = apply(s, lens, t, threads);
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(testutil::max_abs_diff(out.c[ch].view(), reference.c[ch].view()), 1e-4)
            << to_string(t) << " " << threads;
    }
}

// Frames whose sizes leave a tail on every vector width and an odd full-res column (whose
// 2x2 block the downsample clamps), with non-finite colour: every target against the
// reference, and thread counts alike.
TEST(Layered, OddSizedFramesMatchTheReferenceOnEveryTarget) {
  for (const auto& [w, h] : {std::pair{83, 51}, std::pair{97, 34}}) {
    RgbImage color = testutil::random_color(w, h, static_cast<std::uint32_t>(w));
    // NaN in each corner of a 2x2 block (four blocks), and in every channel.
    for (int k = 0; k < 4; ++k)
      color.c[k % 3].at(4 * k + (k & 1) + 2, 10 + (k >> 1)) =
          std::numeric_limits<float>::quiet_NaN();
    color.c[0].at(w - 1, h - 1) = std::numeric_limits<float>::infinity();
    color.c[2].at(w / 3, h / 2) = 200.0f;  // a highlight
    Plane depth(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        depth.at(x, y) = ((x / 7 + y / 5) % 4 == 0) ? 0.7f : 1.5f + 0.2f * ((x * 13 + y * 7) % 29);
    auto run = [&](Target t, int threads) {
      DofSettings settings;
      settings.method = "layered";
      settings.coc.lens = ThinLens{50, 1.4f, 2.0f, 36};
      settings.coc.max_coc_px = 24;
      settings.target = t;
      settings.threads = threads;
      DepthOfField dof(settings);
      RgbImage out(w, h);
      dof.apply(color.view(), depth.view(), out.view());
      return out;
    };
    const RgbImage reference = run(Target::Scalar, 1);
    for (Target t : available_targets())
      for (int threads : {1, 3}) {
        const RgbImage out = run(t, threads);
        for (int ch = 0; ch < 3; ++ch)
          EXPECT_LE(testutil::max_abs_diff(out.c[ch].view(), reference.c[ch].view()), 4e-4)
              << to_string(t) << " " << threads << " threads, " << w << "x" << h;
      }
  }
}
