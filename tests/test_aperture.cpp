// Discs in the aperture's shape: a single bright point through the layered method against the
// analytic polygon (blades, rotation, anamorphic ratio), the lens's inversion between a point
// before and one behind the focus plane, the energy a disc keeps, and which methods refuse a
// shaped aperture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "aperture_shape.h"
#include "postfx/dof.h"

using namespace postfx;

namespace {

constexpr int kW = 192, kH = 128;
constexpr float kPoint = 100.0f;  // the point's linear colour, each of its 2x2 pixels

// A lens whose CoC at infinity is `coc_px` wide at kW pixels, focused at 5 m, with this aperture.
ThinLens shaped_lens(float coc_px, const base::Aperture& aperture) {
  ThinLens l;
  l.focal_length_mm = 50;
  l.focus_m = 5;
  l.sensor_width_mm = 36;
  l.f_number = static_cast<float>(0.05 * 0.05 / 5.0 / 0.036 * kW / coc_px);
  l.aperture = aperture;
  return l;
}

// The layered method on this lens, with a clamp wide enough for the tests' discs.
DofSettings layered(const ThinLens& lens, const MethodParams& params = {},
                    Target target = Target::Best) {
  DofSettings s;
  s.method = "layered";
  s.params = params;
  s.coc.lens = lens;
  s.coc.max_coc_px = 96;
  s.target = target;
  s.threads = 2;
  return s;
}

// A black frame at one depth with a 2x2 light of kPoint at (lx, ly) (its top-left pixel).
struct PointFrame {
  RgbImage color{kW, kH};
  Plane depth{kW, kH};
};
PointFrame point_frame(int lx, int ly, float depth, int size = 2) {
  PointFrame f;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool on = x >= lx && x < lx + size && y >= ly && y < ly + size;
      for (int c = 0; c < 3; ++c) f.color.c[c].at(x, y) = on ? kPoint : 0.0f;
      f.depth.at(x, y) = depth;
    }
  return f;
}

RgbImage apply_layered(const DofSettings& s, const PointFrame& f) {
  DepthOfField dof(s);
  RgbImage out(kW, kH);
  dof.apply(f.color.view(), f.depth.view(), out.view());
  return out;
}

struct Disc {
  double iou = 0;  // of the pixels above half the plateau against the thin lens's disc
  double iou_upright = 0, iou_turned = 0;  // against the aperture upright, and turned
  double energy = 0;                       // the output's total over the point's
  double flatness = 0;  // the spread (std / mean) of the values well inside the disc
};

// A 2x2 point (on one quarter-res texel) at signed CoC `coc_px` on a black background of the
// same depth, through the layered method; its disc against the analytic one.
Disc point_disc(const base::Aperture& aperture, float coc_px, bool lens_inversion,
                Target target = Target::Best) {
  const ThinLens lens = shaped_lens(80.0f, aperture);
  const float scale = thin_lens_scale_px(lens, kW);
  const float depth = lens.focus_m / (1.0f - coc_px / scale);
  const int px = 96, py = 64;  // the point's top-left pixel; its centre is at (96, 64) + 0.5
  const RgbImage out =
      apply_layered(layered(lens, {{"lens-inversion", lens_inversion ? 1 : 0}}, target),
                    point_frame(px, py, depth));

  const double r = 0.5 * std::abs(coc_px), cx = px + 1.0, cy = py + 1.0;
  double total = 0, peak = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      total += out.c[1].at(x, y);
      if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) < 0.4 * r)
        peak = std::max<double>(peak, out.c[1].at(x, y));
    }
  auto iou = [&](bool upright) {
    double both = 0, either = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const bool lit = out.c[1].at(x, y) > 0.5 * peak;
        const bool in =
            testutil::inside_disc(aperture, (x + 0.5 - cx) / r, (y + 0.5 - cy) / r, upright);
        both += lit && in;
        either += lit || in;
      }
    return either > 0 ? both / either : 0.0;
  };
  Disc d;
  d.iou_upright = iou(false);
  d.iou_turned = iou(true);
  d.iou = coc_px < 0 && lens_inversion ? d.iou_turned : d.iou_upright;
  d.energy = total / (4.0 * kPoint);
  // Well inside: within 0.7 of the radius the aperture's narrowest extent allows.
  const double inner =
      0.7 * r * (aperture.blades ? std::cos(3.14159265 / aperture.blades) : 1.0) / aperture.ratio;
  double sum = 0, sum2 = 0, n = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) < inner) {
        const double v = out.c[1].at(x, y);
        sum += v;
        sum2 += v * v;
        n += 1;
      }
  const double mean = sum / n;
  d.flatness = std::sqrt(std::max(sum2 / n - mean * mean, 0.0)) / mean;
  return d;
}

}  // namespace

// 5 and 6 blades at two rotations, and an anamorphic ratio of 1.5: the far point's disc is the
// aperture upright, at the CoC's size.
TEST(Aperture, FarPointDiscIsTheUprightPolygon) {
  for (const base::Aperture a :
       {base::Aperture{5, 0, 1}, base::Aperture{5, 20, 1}, base::Aperture{6, 0, 1},
        base::Aperture{6, 15, 1}, base::Aperture{0, 0, 1.5f}, base::Aperture{0, 0, 1}}) {
    const Disc d = point_disc(a, 16.0f, false);
    std::printf("%d blades at %.0f deg, ratio %.1f: IoU %.3f, energy %.3f\n", a.blades,
                a.rotation_deg, a.ratio, d.iou, d.energy);
    EXPECT_GE(d.iou, 0.85) << a.blades << " blades at " << a.rotation_deg;
    EXPECT_NEAR(d.energy, 1.0, 0.05) << a.blades << " blades at " << a.rotation_deg;
  }
}

// A 5-bladed polygon is not symmetric under a half turn, so the disc tells which way it
// points: with the lens's inversion on, a point before the focus plane shows the aperture
// turned and one behind it upright; with it off (the default) both show it upright. A pentagon
// and its half turn overlap by 0.82 (IoU), so the wrong orientation scores that much.
TEST(Aperture, OddBladesInvertBetweenNearAndFarOnlyWithLensInversion) {
  const base::Aperture five{5, 0, 1};
  for (bool inversion : {false, true}) {
    const Disc near_disc = point_disc(five, -16.0f, inversion);
    const Disc far_disc = point_disc(five, 16.0f, inversion);
    std::printf("inversion %d: near upright %.3f turned %.3f, far upright %.3f turned %.3f\n",
                inversion, near_disc.iou_upright, near_disc.iou_turned, far_disc.iou_upright,
                far_disc.iou_turned);
    EXPECT_GE(far_disc.iou_upright, 0.85);
    EXPECT_LT(far_disc.iou_turned, far_disc.iou_upright - 0.05);
    if (inversion) {
      EXPECT_GE(near_disc.iou_turned, 0.85);
      EXPECT_LT(near_disc.iou_upright, near_disc.iou_turned - 0.05);
    } else {
      EXPECT_GE(near_disc.iou_upright, 0.85);
      EXPECT_LT(near_disc.iou_turned, near_disc.iou_upright - 0.05);
    }
  }
}

TEST(Aperture, TargetsAgreeOnShapedDiscs) {
  const base::Aperture a{6, 10, 1.25f};  // (the cat-eye's targets: in the GL test's frames)
  const Disc reference = point_disc(a, 16.0f, true, Target::Scalar);
  for (Target t : available_targets()) {
    const Disc d = point_disc(a, 16.0f, true, t);
    EXPECT_NEAR(d.iou, reference.iou, 1e-3) << to_string(t);
    EXPECT_NEAR(d.energy, reference.energy, 1e-4) << to_string(t);
  }
}

TEST(Aperture, MethodsThatDrawRoundDiscsRefuseAShapedAperture) {
  DofSettings s;
  s.coc.lens.aperture = base::Aperture{6, 0, 1};
  for (const MethodInfo* m : methods()) {
    s.method = m->name;
    const std::string err = validate(s);
    if (m->shapes_aperture) {
      EXPECT_EQ(err, "") << m->name;
    } else {
      EXPECT_NE(err.find("round discs only"), std::string::npos) << m->name << ": " << err;
      EXPECT_NE(err.find("layered"), std::string::npos) << err;
    }
  }
  s.method = "layered";
  s.coc.lens.aperture = base::Aperture{2, 0, 1};
  EXPECT_NE(validate(s), "");
  s.coc.lens.aperture = base::Aperture{0, 0, 0.5f};
  EXPECT_NE(validate(s), "");
  // A round aperture turned is still round: every method takes it.
  s.coc.lens.aperture = base::Aperture{0, 30, 1};
  for (const MethodInfo* m : methods()) {
    s.method = m->name;
    EXPECT_EQ(validate(s), "") << m->name;
  }
}

// A disc far wider than the dense gather's (48 px: the gather's rings would sample the point at
// a few hundred places and break its disc into rings): a bright point's disc is drawn whole by
// the highlight splat, flat, at its energy and in its shape, before and behind the focus plane.
TEST(Aperture, LargeDiscOfABrightPointIsFlatAndKeepsItsEnergy) {
  for (const base::Aperture a :
       {base::Aperture{0, 0, 1}, base::Aperture{6, 15, 1}, base::Aperture{5, 0, 1.5f}})
    for (float coc : {48.0f, -48.0f}) {
      const Disc d = point_disc(a, coc, true);
      std::printf("%d blades, ratio %.1f, CoC %+.0f px: IoU %.3f, energy %.4f, flatness %.4f\n",
                  a.blades, a.ratio, coc, d.iou, d.energy, d.flatness);
      EXPECT_GE(d.iou, 0.9) << a.blades << " blades, CoC " << coc;
      EXPECT_NEAR(d.energy, 1.0, 0.02) << a.blades << " blades, CoC " << coc;
      EXPECT_LE(d.flatness, 0.05) << a.blades << " blades, CoC " << coc;
    }
}

// A light five quarter-res texels wide (10 px) whose disc is large (48 px): the texels at its
// edge, whose highlight test's ring runs through the light itself, give up their excess as the
// centre's do, so the whole light is splatted: a flat disc at the light's energy, not a plateau
// with the gather's rings of sparse samples through it.
TEST(Aperture, WideLightsDiscIsFlatAndKeepsItsEnergy) {
  const ThinLens lens = shaped_lens(80.0f, base::Aperture{0, 0, 1});
  const float scale = thin_lens_scale_px(lens, kW);
  const int size = 10, lx = 92, ly = 60;
  for (float coc : {48.0f, -48.0f}) {
    const float depth = lens.focus_m / (1.0f - coc / scale);
    const RgbImage out = apply_layered(layered(lens), point_frame(lx, ly, depth, size));
    const double cx = lx + 0.5 * size, cy = ly + 0.5 * size, r = 0.5 * std::abs(coc);
    double total = 0, sum = 0, sum2 = 0, n = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const double v = out.c[1].at(x, y);
        total += v;
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) < 0.5 * r) {
          sum += v;
          sum2 += v * v;
          n += 1;
        }
      }
    const double mean = sum / n;
    const double flatness = std::sqrt(std::max(sum2 / n - mean * mean, 0.0)) / mean;
    const double energy = total / (size * size * kPoint);
    std::printf("CoC %+.0f px: energy %.4f, flatness %.4f\n", coc, energy, flatness);
    EXPECT_NEAR(energy, 1.0, 0.02) << "CoC " << coc;
    EXPECT_LE(flatness, 0.05) << "CoC " << coc;
  }
}

// A sharp bar in front of a far light just beside it: the light's disc (40 px) is cut by the
// bar, not drawn over it, and shows on both sides of it.
TEST(Aperture, SharpBarInFrontCutsAFarHighlightsDisc) {
  const ThinLens lens = shaped_lens(80.0f, base::Aperture{6, 0, 1});
  const float far_depth = lens.focus_m / (1.0f - 40.0f / thin_lens_scale_px(lens, kW));
  const int bar0 = 92, bar1 = 99, light = 102, py = 64;  // the light's centre: x 103, y 65
  RgbImage color(kW, kH);
  Plane depth(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool bar = x >= bar0 && x <= bar1;
      const bool on = (x == light || x == light + 1) && (y == py || y == py + 1);
      for (int c = 0; c < 3; ++c) color.c[c].at(x, y) = bar ? 0.2f : on ? kPoint : 0.0f;
      depth.at(x, y) = bar ? lens.focus_m : far_depth;
    }
  DepthOfField dof(layered(lens));
  RgbImage out(kW, kH);
  dof.apply(color.view(), depth.view(), out.view());
  // The bar's pixels two in from its edges, within the disc, keep the bar's colour.
  double worst = 0;
  for (int y = py - 12; y <= py + 12; ++y)
    for (int x = bar0 + 2; x <= bar1 - 2; ++x)
      worst = std::max(worst, std::abs(out.c[1].at(x, y) - 0.2));
  EXPECT_LT(worst, 0.01) << "the far disc is drawn over the sharp bar";
  // Light on both sides of the bar, inside the disc (radius 20 about x 103).
  EXPECT_GT(out.c[1].at(bar0 - 6, py), 0.05);
  EXPECT_GT(out.c[1].at(light + 10, py), 0.05);
}

// A blurred black bar (CoC -32 px, 12 px wide) before a far light (disc 64 px) just beside
// it: the bar takes a strip out of the light's disc where the thin lens says its rays are
// blocked, in aperture space. A ray through aperture point u reaches pixel p from the light
// when p = h + R_h u and passes the bar's depth at x = p + |R_n| u, so the bar [b0, b1) hides
// (p - h) in [b0 - h, b1 - h] / (1 + |R_n| / R_h): a strip 8 px wide centred 6 px from the
// light, where dimming the disc by the bar's opacity would centre a 12 px dip on the bar (9 px
// away) and dim the disc beside the bar too. On every target.
TEST(Aperture, BlurredNearBarCutsAFarHighlightsDiscWhereItsRaysAreBlocked) {
  const ThinLens lens = shaped_lens(80.0f, base::Aperture{0, 0, 1});
  const float scale = thin_lens_scale_px(lens, kW);
  const float far_depth = lens.focus_m / (1.0f - 64.0f / scale);
  const float near_depth = lens.focus_m / (1.0f + 32.0f / scale);
  const int bar0 = 100, bar1 = 112, lx = 96, ly = 64;  // the light's centre: (97, 65)
  const double h = lx + 1.0, rh = 32.0, rn = 16.0;
  PointFrame f = point_frame(lx, ly, far_depth);
  for (int y = 0; y < kH; ++y)
    for (int x = bar0; x < bar1; ++x) {
      for (int c = 0; c < 3; ++c) f.color.c[c].at(x, y) = 0.0f;
      f.depth.at(x, y) = near_depth;
    }
  const double strip0 = h + (bar0 - h) / (1.0 + rn / rh), strip1 = h + (bar1 - h) / (1.0 + rn / rh);
  for (Target t : available_targets()) {
    const RgbImage out = apply_layered(layered(lens, {}, t), f);
    // The disc's middle rows: its level left of the bar's blur, where nothing occludes, and the
    // dip's centre and width (its darkness summed) inside the disc.
    double plateau = 0, n = 0;
    for (int y = ly - 4; y <= ly + 5; ++y)
      for (int x = 76; x < 84; ++x) {
        plateau += out.c[1].at(x, y);
        n += 1;
      }
    plateau /= n;
    double dark = 0, dark_x = 0, beside = 0;
    for (int y = ly - 4; y <= ly + 5; ++y) {
      for (int x = static_cast<int>(h - 20); x < static_cast<int>(h + 20); ++x) {
        const double d = std::max(0.0, 1.0 - out.c[1].at(x, y) / plateau);
        dark += d;
        dark_x += d * (x + 0.5);
      }
      beside += out.c[1].at(bar0 - 6, y) / plateau;  // under the bar's blur, its ray open
    }
    const double centre = dark_x / dark, width = dark / 10.0;
    beside /= 10.0;
    std::printf(
        "%s: dip centred %.2f px from the light (thin lens %.2f), %.2f px wide (%.2f); "
        "the disc beside the bar at %.3f of its level\n",
        to_string(t), centre - h, 0.5 * (strip0 + strip1) - h, width, strip1 - strip0, beside);
    EXPECT_NEAR(centre, 0.5 * (strip0 + strip1), 1.0) << to_string(t);
    EXPECT_NEAR(width, strip1 - strip0, 1.5) << to_string(t);
    EXPECT_GT(beside, 0.95) << to_string(t);
  }
}

// A small light moving across the frame a full-res pixel a frame, over texel boundaries (half
// the time it straddles two quarter-res texels): its disc keeps its energy and its shape, and
// follows the light within a pixel, so it does not flicker.
TEST(Aperture, AMovingSmallLightKeepsItsDiscFromFrameToFrame) {
  const ThinLens lens = shaped_lens(80.0f, base::Aperture{6, 0, 1});
  const float depth = lens.focus_m / (1.0f - 40.0f / thin_lens_scale_px(lens, kW));
  const DofSettings s = layered(lens);
  double first_energy = 0;
  for (int step = 0; step < 6; ++step) {
    const int lx = 90 + step, ly = 64;  // the light's 2x2 pixels' top left
    const RgbImage out = apply_layered(s, point_frame(lx, ly, depth));
    double energy = 0, cx = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        energy += out.c[1].at(x, y);
        cx += out.c[1].at(x, y) * (x + 0.5);
      }
    cx /= energy;
    if (step == 0) first_energy = energy;
    std::printf("light at x %d: energy %.4f of the first frame's, centroid %.2f (light %.2f)\n", lx,
                energy / first_energy, cx, lx + 1.0);
    EXPECT_NEAR(energy / first_energy, 1.0, 0.01) << "step " << step;
    EXPECT_NEAR(cx, lx + 1.0, 1.0) << "step " << step;
  }
}

// A light one pixel wide sits a quarter texel off its quarter-res texel's centre: its disc
// (40 px) is centred on the light, not on the texel, to within a quarter of a pixel (from the
// texel's centre it would be half a pixel off), whichever of the texel's columns it lies in.
TEST(Aperture, ASmallLightsDiscIsCentredOnTheLightNotOnItsTexel) {
  const ThinLens lens = shaped_lens(80.0f, base::Aperture{0, 0, 1});
  const float depth = lens.focus_m / (1.0f - 40.0f / thin_lens_scale_px(lens, kW));
  for (Target t : available_targets())
    for (const int lx : {96, 97}) {
      const RgbImage out = apply_layered(layered(lens, {}, t), point_frame(lx, 64, depth, 1));
      // The half-plateau crossings of the disc's middle row, interpolated between pixels.
      const int y = 64;
      double plateau = 0;
      for (int x = lx - 4; x <= lx + 4; ++x) plateau = std::max<double>(plateau, out.c[1].at(x, y));
      auto crossing = [&](int from, int step) {
        for (int x = from;; x += step) {
          const double a = out.c[1].at(x, y), b = out.c[1].at(x + step, y);
          if (a >= 0.5 * plateau && b < 0.5 * plateau)
            return x + 0.5 + step * (a - 0.5 * plateau) / (a - b);
        }
      };
      const double centre = 0.5 * (crossing(lx, -1) + crossing(lx, 1));
      std::printf("%s, light at x %d: disc centred at %.3f (light %.1f, its texel %.1f)\n",
                  to_string(t), lx, centre, lx + 0.5, 2 * (lx / 2) + 1.0);
      EXPECT_NEAR(centre, lx + 0.5, 0.25) << to_string(t) << ", light at " << lx;
    }
}

// Cat-eye (optional, off by default): a far light near the frame's corner is cut by the
// barrel's circle offset towards the frame's centre, into the analytic lens shape (dof truth
// models no barrel, so the reference is the analytic intersection of the two circles); at
// the centre nothing is cut; the energy stays.
TEST(Aperture, CatEyeCutsDiscsTowardsTheCornersIntoTheLensShape) {
  const ThinLens lens = shaped_lens(80.0f, base::Aperture{});
  const float depth = lens.focus_m / (1.0f - 40.0f / thin_lens_scale_px(lens, kW));
  struct Case {
    int lx, ly;  // the 2x2 light's top-left pixel
  };
  for (const Case k : {Case{96, 64}, Case{30, 24}}) {
    const RgbImage out =
        apply_layered(layered(lens, {{"cat-eye", 60}}), point_frame(k.lx, k.ly, depth));
    // The clip: 0.6 at the corner, in proportion to the light's texel's distance from the
    // quarter-res frame's centre, in aperture coordinates (y up); the cut circle sits at -o.
    const double hw = kW / 2.0, hh = kH / 2.0;
    const double qx = k.lx / 2 + 0.5 - hw / 2, qy = k.ly / 2 + 0.5 - hh / 2;
    const double corner = 0.5 * std::hypot(hw, hh);
    const double ox = 0.6 * qx / corner, oy = -0.6 * qy / corner;
    const double r = 20.0, cx = k.lx + 1.0, cy = k.ly + 1.0;
    double peak = 0, total = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        total += out.c[1].at(x, y);
        peak = std::max<double>(peak, out.c[1].at(x, y));
      }
    double both = 0, either = 0, both_round = 0, either_round = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const bool lit = out.c[1].at(x, y) > 0.5 * peak;
        // Far disc, upright: aperture point (dx, -dy) / r.
        const double ux = (x + 0.5 - cx) / r, uy = -(y + 0.5 - cy) / r;
        const bool round = ux * ux + uy * uy <= 1.0;
        const bool cut = round && (ux + ox) * (ux + ox) + (uy + oy) * (uy + oy) <= 1.0;
        both += lit && cut;
        either += lit || cut;
        both_round += lit && round;
        either_round += lit || round;
      }
    const double iou = both / either, iou_round = both_round / either_round;
    std::printf(
        "light at (%d, %d), clip |o| %.2f: IoU with the cut disc %.3f, with the round one "
        "%.3f, energy %.4f\n",
        k.lx, k.ly, std::hypot(ox, oy), iou, iou_round, total / (4.0 * kPoint));
    EXPECT_GE(iou, 0.9);
    EXPECT_NEAR(total / (4.0 * kPoint), 1.0, 0.02);
    if (std::hypot(ox, oy) > 0.3) {
      EXPECT_LT(iou_round, iou - 0.1);
    }
  }
}
