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

DofSettings settings_for(const std::string& m, Target t, int components = 2) {
  DofSettings s;
  s.method = m;
  s.target = t;
  if (m == "circular") s.params["components"] = components;
  s.threads = 2;
  return s;
}

// A lens whose CoC for a point at infinity is exactly `coc_px` wide at `width` pixels.
ThinLens lens_with_infinity_coc(float coc_px, int width) {
  ThinLens l;
  l.focal_length_mm = 50;
  l.focus_m = 5;
  l.sensor_width_mm = 36;
  // scale = (f/N) f / S1 / sensor * width  ->  solve for N.
  const double f = 0.05;
  l.f_number = static_cast<float>(f * f / l.focus_m / 0.036 * width / coc_px);
  return l;
}

std::vector<std::string> all_methods() {
  return {"poisson", "gaussian", "circular"};
}

}  // namespace

TEST(Coc, ThinLensMatchesTheTextbookFormula) {
  ThinLens l{35.0f, 1.8f, 3.0f, 36.0f};
  const int width = 1920;
  const float scale = thin_lens_scale_px(l, width);
  for (double s2 : {0.5, 1.0, 2.0, 2.9, 3.0, 3.5, 10.0, 1000.0}) {
    const double f = 0.035, a = f / 1.8, s1 = 3.0;
    const double c = a * f * std::abs(s2 - s1) / (s2 * s1) / 0.036 * width;
    const double signed_c = s2 < s1 ? -c : c;
    const double ours = scale * (1.0 - s1 / s2);
    EXPECT_NEAR(ours, signed_c, 1e-3 * std::max(1.0, std::abs(c))) << "S2 = " << s2;
  }
}

TEST(Coc, PassIsSignedClampedAndHandlesSky) {
  DofSettings s = settings_for("gaussian", Target::Scalar);
  s.coc.lens = {50, 1.4f, 2.0f, 36};
  s.coc.max_coc_px = 20;
  DepthOfField dof(s);
  Plane depth(4, 1);
  depth.at(0, 0) = 1.0f;                                    // near: negative
  depth.at(1, 0) = 2.0f;                                    // in focus
  depth.at(2, 0) = 2.2f;                                    // slightly far
  depth.at(3, 0) = std::numeric_limits<float>::infinity();  // sky: clamped far
  Plane coc(4, 1);
  coc_map(s.coc, depth.view(), coc.view());
  const float scale = thin_lens_scale_px(s.coc.lens, 4);
  EXPECT_LT(coc.at(0, 0), 0.0f);
  EXPECT_EQ(coc.at(1, 0), 0.0f);
  EXPECT_NEAR(coc.at(2, 0), scale * (1 - 2.0f / 2.2f), 1e-5);
  EXPECT_EQ(coc.at(3, 0), std::min(scale, 20.0f));
}

// A pinhole (f-number +inf) is a valid lens with no blur at any depth, sky included.
TEST(Coc, PinholeIsValidAndBlursNothing) {
  DofSettings s = settings_for("gaussian", Target::Scalar);
  s.coc.lens = ThinLens::pinhole(50, 2.0f);
  ASSERT_TRUE(s.coc.lens.is_pinhole());
  EXPECT_EQ(validate(s), "");
  EXPECT_EQ(thin_lens_scale_px(s.coc.lens, 1920), 0.0f);
  DepthOfField dof(s);
  Plane depth(3, 1);
  depth.at(0, 0) = 0.5f;
  depth.at(1, 0) = 40.0f;
  depth.at(2, 0) = std::numeric_limits<float>::infinity();
  Plane coc(3, 1);
  coc_map(s.coc, depth.view(), coc.view());
  for (int x = 0; x < 3; ++x) EXPECT_EQ(coc.at(x, 0), 0.0f) << "x = " << x;
}

TEST(Coc, FocalRangeModelIsLinearAndSaturates) {
  DofSettings s = settings_for("gaussian", Target::Scalar);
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
  Plane coc(4, 1);
  coc_map(s.coc, depth.view(), coc.view());
  EXPECT_FLOAT_EQ(coc.at(0, 0), -5.0f);
  EXPECT_FLOAT_EQ(coc.at(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(coc.at(2, 0), 5.0f);
  EXPECT_FLOAT_EQ(coc.at(3, 0), 10.0f);
}

TEST(Downsample, OddSizesAverageTheClampedTwoByTwoBlock) {
  DofSettings s = settings_for("gaussian", Target::Scalar);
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
  for (const std::string& m : all_methods())
    for (Target t : available_targets()) {
      DofSettings s = settings_for(m, t);
      Plane depth = testutil::constant_plane(w, h, s.coc.lens.focus_m);
      DepthOfField dof(s);
      RgbImage out(w, h);
      dof.apply(in.view(), depth.view(), out.view());
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(max_abs_diff(out.c[ch].view(), in.c[ch].view()), 1e-6)
            << m << "/" << to_string(t);
    }
}

// Constant CoC: blurring redistributes light but keeps the image mean (within 0.5 %).
TEST(Dof, ConstantCocConservesEnergyForEveryMethod) {
  const int w = 256, h = 160;
  RgbImage in = testutil::random_color(w, h, 11);
  Plane depth = testutil::constant_plane(w, h, std::numeric_limits<float>::infinity());
  for (const std::string& m : all_methods())
    for (int components : {1, 2, 6}) {
      if (m != "circular" && components != 2) continue;
      DofSettings s = settings_for(m, best_target(), components);
      s.coc.lens = lens_with_infinity_coc(24.0f, w);
      DepthOfField dof(s);
      RgbImage out(w, h);
      dof.apply(in.view(), depth.view(), out.view());
      RgbImage passes_out(w, h);
      testutil::run_passes(dof, in.view(), depth.view(), passes_out.view());
      EXPECT_NEAR(dof.half_coc().at(5, 5), 24.0f, 1e-3);
      for (int ch = 0; ch < 3; ++ch) {
        const double before = mean(in.c[ch].view()), after = mean(out.c[ch].view());
        EXPECT_NEAR(after / before, 1.0, 0.005) << m << " components " << components;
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
  for (const std::string& m : all_methods()) {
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
        EXPECT_EQ(max_abs_diff(outs[0].c[ch].view(), outs[i].c[ch].view()), 0.0) << m;
  }
}

// Issue 13: working memory at 1280x720 (the benchmarks' settings: best target, 2 threads, a
// 32 px clamp), within the seed's. A method that streams keeps, per band (thread), rings of
// 4 + 2R + 1 rows (R = clamp / 4 quarter-res pixels): its x rows (3 floats a pixel for the
// Gaussian, 6C for circular, none for the Poisson gather), the quarter-res colour and CoC,
// and 6 blurred rows for the composite; no whole quarter-res image and no full-res CoC.
TEST(Dof, WorkingMemoryAt720pIsTheRingsWithinTheSeeds) {
  struct Bound {
    const char* method;
    int components;
    int x_floats;  // a pixel of the x half's rows
    double seed_mb;
  };
  for (const Bound& b : {Bound{"gaussian", 2, 3, 1.5}, Bound{"poisson", 2, 0, 1.5},
                         Bound{"circular", 1, 6, 3.75}, Bound{"circular", 2, 12, 6.0}}) {
    DofSettings s = settings_for(b.method, best_target(), b.components);
    ASSERT_EQ(s.coc.max_coc_px, 32.0f);
    DepthOfField dof(s);
    dof.prepare(1280, 720);
    const double row_bytes = 640 * sizeof(float), rows = 4 + 2 * 8 + 1;
    const double bound = s.threads * row_bytes * ((b.x_floats + 4) * rows + 3 * (4 + 2));
    EXPECT_LE(static_cast<double>(dof.working_bytes()), bound) << b.method << " " << b.components;
    EXPECT_LE(bound * 1e-6, b.seed_mb) << b.method << " " << b.components;
    EXPECT_EQ(dof.coc().width, 0) << "no full-res CoC kept";
    EXPECT_EQ(dof.half_color().width(), 0) << "no whole quarter-res colour kept";
    EXPECT_EQ(dof.half_coc().width, 0) << "no whole quarter-res CoC kept";
  }
}

// apply() streams every method but layered (the quarter-res rows made inside each band, the
// composite too); the passes one by one run on whole images. Both must give the same bytes:
// sizes odd and tiny, bands of one or two rows at awkward splits, every target, and a clamp
// raised between frames so the rings grow.
TEST(Dof, StreamedChainEqualsThePassesOneByOne) {
  struct Size {
    int w, h;
  };
  for (const Size sz : {Size{1, 1}, Size{3, 2}, Size{37, 23}, Size{150, 97}}) {
    RgbImage in = testutil::random_color(sz.w, sz.h, 21);
    Plane depth(sz.w, sz.h);
    for (int y = 0; y < sz.h; ++y)
      for (int x = 0; x < sz.w; ++x)
        depth.at(x, y) = 0.4f + 0.2f * static_cast<float>((x * 5 + y * 11) % 61);
    for (const std::string& m : all_methods())
      for (Target t : available_targets())
        for (int threads : {1, 2, 5}) {
          DofSettings s = settings_for(m, t, m == "circular" && threads == 2 ? 1 : 2);
          s.threads = threads;
          s.coc.lens = lens_with_infinity_coc(40.0f, sz.w);  // near pixels reach the clamp
          DepthOfField dof(s);
          for (float clamp : {6.0f, 60.0f}) {
            s.coc.max_coc_px = clamp;
            dof.set_coc(s.coc);
            RgbImage streamed(sz.w, sz.h), passes(sz.w, sz.h);
            dof.apply(in.view(), depth.view(), streamed.view());
            testutil::run_passes(dof, in.view(), depth.view(), passes.view());
            for (int ch = 0; ch < 3; ++ch)
              EXPECT_EQ(max_abs_diff(streamed.c[ch].view(), passes.c[ch].view()), 0.0)
                  << m << "/" << to_string(t) << " " << sz.w << "x" << sz.h << " threads "
                  << threads << " clamp " << clamp;
          }
        }
  }
}

// The rolling bands are sized by the CoC clamp: a chain whose clamp grows between frames
// (set_coc, as a game pulls focus) gives a fresh chain's output, on any thread count.
TEST(Dof, RollingBandsFollowTheClampBetweenFrames) {
  const int w = 150, h = 97;
  RgbImage in = testutil::random_color(w, h, 9);
  Plane depth(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      depth.at(x, y) = 0.4f + 0.2f * static_cast<float>((x * 5 + y * 11) % 61);
  for (const char* m : {"gaussian", "circular"})
    for (Target t : {Target::Scalar, best_target()})
      for (int threads : {1, 3}) {
        DofSettings s = settings_for(m, t);
        s.threads = threads;
        s.coc.lens = lens_with_infinity_coc(40.0f, w);  // near pixels reach the clamp
        s.coc.max_coc_px = 6;
        DepthOfField grown(s);
        RgbImage out(w, h), fresh_out(w, h);
        grown.apply(in.view(), depth.view(), out.view());
        s.coc.max_coc_px = 60;
        grown.set_coc(s.coc);
        grown.apply(in.view(), depth.view(), out.view());
        DepthOfField fresh(s);
        fresh.apply(in.view(), depth.view(), fresh_out.view());
        for (int ch = 0; ch < 3; ++ch)
          EXPECT_EQ(max_abs_diff(out.c[ch].view(), fresh_out.c[ch].view()), 0.0)
              << m << "/" << to_string(t) << " threads " << threads;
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
  EXPECT_TRUE(bad([](DofSettings& s) { s.params["components"] = 7; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.params["radius"] = 0; }));
  auto method = [](const char* name, const char* param, double v) {
    return [=](DofSettings& s) {
      s.method = name;
      s.params[param] = v;
    };
  };
  EXPECT_TRUE(bad(method("circular", "components", 2.5)));
  EXPECT_TRUE(bad(method("poisson", "points", 11)));
  EXPECT_TRUE(bad(method("poisson", "points", 65)));
  EXPECT_FALSE(bad(method("poisson", "points", 64)));
  EXPECT_TRUE(bad(method("gaussian", "taps", 12)));
  EXPECT_TRUE(bad(method("gaussian", "sigma", 0.05)));
  EXPECT_FALSE(bad(method("gaussian", "sigma", 4)));
  EXPECT_TRUE(bad(method("gaussian", "points", 32)));  // another method's parameter
  EXPECT_TRUE(bad([](DofSettings& s) { s.method = "bilateral"; }));
  EXPECT_TRUE(bad([](DofSettings& s) { s.coc.max_coc_px = std::nanf(""); }));
  EXPECT_THROW(DepthOfField([] {
                 DofSettings s;
                 s.coc.lens.f_number = 0;
                 return s;
               }()),
               std::invalid_argument);
}

TEST(Registry, EveryPresetIsValidAndEveryTierExists) {
  ASSERT_FALSE(methods().empty());
  for (const MethodInfo* m : methods()) {
    EXPECT_EQ(find_method(m->name), m);
    for (const char* tier : {"low", "medium", "high"})
      EXPECT_NE(find_tier(*m, tier), nullptr) << m->name << " has no " << tier << " preset";
    for (const Preset& p : m->presets) {
      const DofSettings s = with_preset(DofSettings{}, *m, p);
      EXPECT_EQ(s.method, m->name);
      EXPECT_EQ(validate(s), "") << p.name;
      EXPECT_EQ(find_preset(*m, p.name), &p);
    }
    for (const ParamSpec& spec : m->params) {
      DofSettings s;
      s.method = m->name;
      s.params[spec.name] = spec.default_value;
      EXPECT_EQ(validate(s), "") << m->name << " " << spec.name;
      s.params[spec.name] = spec.max + 1;
      EXPECT_NE(validate(s), "") << m->name << " " << spec.name << " above its range";
    }
  }
  EXPECT_EQ(find_method("no such method"), nullptr);
}

TEST(Registry, NextMethodVisitsEveryMethodThenWraps) {
  std::string name = default_method().name;
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < methods().size(); ++i) {
    seen.push_back(name);
    name = next_method(name).name;
  }
  EXPECT_EQ(name, default_method().name);
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::unique(seen.begin(), seen.end()), seen.end());
}

TEST(Registry, DescribeAndPassNamesComeFromTheMethod) {
  DofSettings s;
  s.method = "gaussian";
  s.params["taps"] = 7;
  EXPECT_EQ(describe(*find_method("gaussian"), s.params), "gaussian (taps 7, sigma 0.5)");
  DepthOfField dof(s);
  const std::vector<std::string> expected = {"coc", "downsample", "blur", "composite"};
  EXPECT_EQ(dof.pass_names(), expected);
  RgbImage color = testutil::random_color(32, 16, 5), out(32, 16);
  Plane depth = testutil::constant_plane(32, 16, 9.0f);
  PassTimes t;
  // The Gaussian streams: apply() runs its passes as one, named after them.
  dof.apply(color.view(), depth.view(), out.view(), &t);
  ASSERT_EQ(t.passes.size(), 1u);
  EXPECT_EQ(t.passes[0].name, "coc+downsample+blur+composite");
  EXPECT_EQ(t.ms("no such pass"), 0.0);
  // Layered does not: apply()'s times are its passes'.
  DofSettings l;
  l.method = "layered";
  DepthOfField layered(l);
  layered.apply(color.view(), depth.view(), out.view(), &t);
  ASSERT_EQ(t.passes.size(), layered.pass_names().size());
  for (std::size_t i = 0; i < t.passes.size(); ++i)
    EXPECT_EQ(t.passes[i].name, layered.pass_names()[i]);
  // The shared passes: the Gaussian's CoC, downsample and composite; none of layered's, whose
  // downsample and composite are its own under the same names, and whose CoC is full-res.
  for (std::size_t i = 0; i < dof.pass_names().size(); ++i)
    EXPECT_EQ(dof.pass_is_shared(i), dof.pass_names()[i] != "blur") << i;
  ASSERT_EQ(layered.pass_names()[1], "downsample");
  ASSERT_EQ(layered.pass_names().back(), "composite");
  for (std::size_t i = 0; i < layered.pass_names().size(); ++i)
    EXPECT_FALSE(layered.pass_is_shared(i)) << layered.pass_names()[i];
  EXPECT_FALSE(layered.pass_is_shared(layered.pass_names().size()));
}
