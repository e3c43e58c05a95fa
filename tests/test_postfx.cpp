// Correctness of the postfx passes: identities, energy, kernel quality, disc size, halo fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "postfx/dof.h"
#include "postfx/kernels.h"
#include "test_util.h"

using namespace postfx;
using testutil::max_abs_diff;
using testutil::mean;

namespace {

DofSettings settings_for(Method m, Target t, int components = 2) {
  DofSettings s;
  s.method = m;
  s.target = t;
  s.circular_components = components;
  s.threads = 2;
  return s;
}

// A lens whose CoC for a point at infinity is exactly `coc_px` wide at `width` pixels.
ThinLens lens_with_infinity_coc(float coc_px, int width) {
  ThinLens l;
  l.focal_length_mm = 50;
  l.focus_m = 5;
  l.sensor_width_mm = 36;
  // scale = (f/N) f / (S1 - f) / sensor * width  ->  solve for N.
  const double f = 0.05;
  l.f_number = static_cast<float>(f * f / (l.focus_m - f) / 0.036 * width / coc_px);
  return l;
}

std::vector<Method> all_methods() {
  return {Method::Poisson, Method::Gaussian, Method::Circular};
}

}  // namespace

TEST(Coc, ThinLensMatchesTheTextbookFormula) {
  ThinLens l{35.0f, 1.8f, 3.0f, 36.0f};
  const int width = 1920;
  const float scale = thin_lens_scale_px(l, width);
  for (double s2 : {0.5, 1.0, 2.0, 2.9, 3.0, 3.5, 10.0, 1000.0}) {
    const double f = 0.035, a = f / 1.8, s1 = 3.0;
    const double c = a * f * std::abs(s2 - s1) / (s2 * (s1 - f)) / 0.036 * width;
    const double signed_c = s2 < s1 ? -c : c;
    const double ours = scale * (1.0 - s1 / s2);
    EXPECT_NEAR(ours, signed_c, 1e-3 * std::max(1.0, std::abs(c))) << "S2 = " << s2;
  }
}

TEST(Coc, PassIsSignedClampedAndHandlesSky) {
  DofSettings s = settings_for(Method::Gaussian, Target::Scalar);
  s.coc.lens = {50, 1.4f, 2.0f, 36};
  s.coc.max_coc_px = 20;
  DepthOfField dof(s);
  Plane depth(4, 1);
  depth.at(0, 0) = 1.0f;                                    // near: negative
  depth.at(1, 0) = 2.0f;                                    // in focus
  depth.at(2, 0) = 2.2f;                                    // slightly far
  depth.at(3, 0) = std::numeric_limits<float>::infinity();  // sky: clamped far
  dof.prepare(4, 1);
  dof.pass_coc(depth.view());
  const float scale = thin_lens_scale_px(s.coc.lens, 4);
  EXPECT_LT(dof.coc().at(0, 0), 0.0f);
  EXPECT_EQ(dof.coc().at(1, 0), 0.0f);
  EXPECT_NEAR(dof.coc().at(2, 0), scale * (1 - 2.0f / 2.2f), 1e-5);
  EXPECT_EQ(dof.coc().at(3, 0), std::min(scale, 20.0f));
}

TEST(Coc, FocalRangeModelIsLinearAndSaturates) {
  DofSettings s = settings_for(Method::Gaussian, Target::Scalar);
  s.coc.model = CocModelKind::FocalRange;
  s.coc.lens.focus_m = 4;
  s.coc.focal_range_m = 2;
  s.coc.max_coc_px = 10;
  DepthOfField dof(s);
  Plane depth(4, 1);
  depth.at(0, 0) = 3.0f;
  depth.at(1, 0) = 4.0f;
  depth.at(2, 0) = 5.0f;
  depth.at(3, 0) = 100.0f;
  dof.prepare(4, 1);
  dof.pass_coc(depth.view());
  EXPECT_FLOAT_EQ(dof.coc().at(0, 0), -5.0f);
  EXPECT_FLOAT_EQ(dof.coc().at(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(dof.coc().at(2, 0), 5.0f);
  EXPECT_FLOAT_EQ(dof.coc().at(3, 0), 10.0f);
}

TEST(Downsample, OddSizesAverageTheClampedTwoByTwoBlock) {
  DofSettings s = settings_for(Method::Gaussian, Target::Scalar);
  for (Target t : available_targets()) {
    s.target = t;
    DepthOfField dof(s);
    const int w = 37, h = 5;  // odd both ways; 37 also leaves SIMD tails
    RgbImage color(w, h);
    Plane depth = testutil::constant_plane(w, h, s.coc.lens.focus_m);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < 3; ++ch) color.c[ch].at(x, y) = static_cast<float>(x + 100 * y + ch);
    dof.prepare(w, h);
    dof.pass_coc(depth.view());
    dof.pass_downsample(color.view());
    ASSERT_EQ(dof.half_color().width(), 19);
    ASSERT_EQ(dof.half_color().height(), 3);
    // Interior block: mean of x in {2i, 2i+1}, y in {2j, 2j+1}.
    EXPECT_FLOAT_EQ(dof.half_color().c[0].at(3, 1), 6.5f + 100 * 2.5f) << to_string(t);
    // Last column and row are clamped: x = 36 only, y = 4 only.
    EXPECT_FLOAT_EQ(dof.half_color().c[2].at(18, 2), 36.0f + 400.0f + 2) << to_string(t);
  }
}

// CoC = 0 everywhere: every method, every target returns the input.
TEST(Dof, ZeroCocIsIdentityForEveryMethodAndTarget) {
  const int w = 61, h = 35;
  RgbImage in = testutil::random_color(w, h, 7);
  for (Method m : all_methods())
    for (Target t : available_targets()) {
      DofSettings s = settings_for(m, t);
      Plane depth = testutil::constant_plane(w, h, s.coc.lens.focus_m);
      DepthOfField dof(s);
      RgbImage out(w, h);
      dof.apply(in.view(), depth.view(), out.view());
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(max_abs_diff(out.c[ch].view(), in.c[ch].view()), 1e-6)
            << to_string(m) << "/" << to_string(t);
    }
}

// Constant CoC: blurring redistributes light but keeps the image mean (within 0.5 %).
TEST(Dof, ConstantCocConservesEnergyForEveryMethod) {
  const int w = 256, h = 160;
  RgbImage in = testutil::random_color(w, h, 11);
  Plane depth = testutil::constant_plane(w, h, std::numeric_limits<float>::infinity());
  for (Method m : all_methods())
    for (int components : {1, 2, 6}) {
      if (m != Method::Circular && components != 2) continue;
      DofSettings s = settings_for(m, best_target(), components);
      s.coc.lens = lens_with_infinity_coc(24.0f, w);
      DepthOfField dof(s);
      RgbImage out(w, h);
      dof.apply(in.view(), depth.view(), out.view());
      EXPECT_NEAR(dof.coc().at(10, 10), 24.0f, 1e-3);
      for (int ch = 0; ch < 3; ++ch) {
        const double before = mean(in.c[ch].view()), after = mean(out.c[ch].view());
        EXPECT_NEAR(after / before, 1.0, 0.005) << to_string(m) << " components " << components;
      }
    }
}

TEST(Dof, OutputDoesNotDependOnThreadCount) {
  const int w = 203, h = 117;
  RgbImage in = testutil::random_color(w, h, 3);
  Plane depth(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      depth.at(x, y) = 0.6f + 0.15f * static_cast<float>((x * 7 + y * 13) % 97);
  for (Method m : all_methods()) {
    std::vector<RgbImage> outs;
    for (int threads : {1, 2, 7}) {
      DofSettings s = settings_for(m, best_target());
      s.threads = threads;
      DepthOfField dof(s);
      outs.emplace_back(w, h);
      dof.apply(in.view(), depth.view(), outs.back().view());
    }
    for (std::size_t i = 1; i < outs.size(); ++i)
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_EQ(max_abs_diff(outs[0].c[ch].view(), outs[i].c[ch].view()), 0.0) << to_string(m);
  }
}

TEST(Settings, ValidateRejectsOutOfRangeValues) {
  auto bad = [](auto mutate) {
    DofSettings s;
    mutate(s);
    return !validate(s).empty();
  };
  EXPECT_TRUE(validate(DofSettings{}).empty());
  EXPECT_TRUE(bad([](DofSettings& s) { s.coc.lens.f_number = 0; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.coc.lens.f_number = -2; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.coc.lens.focus_m = 0.04f; }));  // inside 50 mm
  EXPECT_TRUE(bad([](DofSettings& s) { s.circular_components = 7; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.circular_radius = 0; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.poisson_points = 11; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.poisson_points = 65; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.gaussian_taps = 12; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.coc.max_coc_px = std::nanf(""); }));
  EXPECT_THROW(DepthOfField([] {
                 DofSettings s;
                 s.coc.lens.f_number = 0;
                 return s;
               }()),
               std::invalid_argument);
}
