// Every SIMD target against the scalar reference, pass by pass, on random images with random
// CoC. Tolerance: the SIMD path fuses multiply-adds and the reference does not, so results
// differ by float rounding. We allow 2e-5 of the value range per pass (1e-4 for the circular
// passes with 3+ components, whose large A/B coefficients cancel).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>

#include "postfx/dof.h"
#include "test_util.h"

using namespace postfx;
using testutil::max_abs_diff;

namespace {

struct Frame {
  RgbImage color;
  Plane depth;
};

// Odd sizes leave row tails on every vector width; depths from 0.3 m to sky.
Frame random_frame(int w, int h, std::uint32_t seed) {
  Frame f{testutil::random_color(w, h, seed), Plane(w, h)};
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float r = u(rng);
      f.depth.at(x, y) = r > 0.95f ? std::numeric_limits<float>::infinity() : 0.3f + 30.0f * r * r;
    }
  return f;
}

struct Case {
  std::string method;
  int components;
  CocModelKind model;
};

std::string name(const Case& c, Target t) {
  return std::string(c.method) + std::to_string(c.components) + "/" + to_string(t);
}

}  // namespace

TEST(Simd, EveryPassOfEveryTargetMatchesTheScalarReference) {
  const Frame f = random_frame(83, 51, 5);
  const Case cases[] = {{"poisson", 0, CocModelKind::ThinLens},
                        {"gaussian", 0, CocModelKind::ThinLens},
                        {"circular", 1, CocModelKind::ThinLens},
                        {"circular", 2, CocModelKind::FocalRange},
                        {"circular", 6, CocModelKind::ThinLens}};
  int compared = 0;
  for (const Case& c : cases) {
    DofSettings s;
    s.method = c.method;
    if (s.method == "circular") s.params["components"] = std::max(1, c.components);
    s.coc.model = c.model;
    s.coc.lens = ThinLens{50, 1.4f, 3.0f, 36};
    s.coc.focal_range_m = 4;
    s.coc.max_coc_px = 24;
    s.target = Target::Scalar;
    // The reference, pass by pass, keeping the quarter-res colour before the separable blurs
    // write over it.
    DepthOfField ref(s);
    ref.prepare(83, 51);
    ref.pass_coc(f.depth.view());
    ref.pass_downsample(f.color.view());
    RgbImage ref_half(ref.half_color().width(), ref.half_color().height());
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < ref_half.height(); ++y)
        for (int x = 0; x < ref_half.width(); ++x)
          ref_half.c[ch].at(x, y) = ref.half_color().c[ch].at(x, y);
    ref.pass_blur();
    RgbImage ref_out(83, 51);
    ref.pass_composite(f.color.view(), f.depth.view(), ref_out.view());
    const float tol = c.components >= 3 ? 1e-4f : 2e-5f;
    const float range = 4.0f;  // colour values are in [0, 4)
    for (Target t : available_targets()) {
      if (t == Target::Scalar) continue;
      s.target = t;
      DepthOfField simd(s);
      simd.prepare(83, 51);
      // Compare after every pass, so a difference points at the pass that made it.
      // The CoC pass makes the quarter-res CoC from the depth (these methods keep no full-res
      // one).
      simd.pass_coc(f.depth.view());
      EXPECT_LE(max_abs_diff(simd.half_coc(), ref.half_coc()), 1e-5 * s.coc.max_coc_px)
          << name(c, t) << " coc";
      simd.pass_downsample(f.color.view());
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(max_abs_diff(simd.half_color().c[ch], ref_half.c[ch].view()), 1e-6 * range)
            << name(c, t) << " downsample";
      simd.pass_blur();
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(max_abs_diff(simd.blurred().c[ch], ref.blurred().c[ch]), tol * range)
            << name(c, t) << " blur channel " << ch;
      RgbImage out(83, 51);
      simd.pass_composite(f.color.view(), f.depth.view(), out.view());
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_LE(max_abs_diff(out.c[ch].view(), ref_out.c[ch].view()), tol * range)
            << name(c, t) << " composite";
      ++compared;
    }
  }
  // The machine always has at least one SIMD target beside the reference.
  EXPECT_GE(compared, 5);
}

TEST(Simd, ForcingATargetTheCpuLacksIsAClearError) {
  const auto avail = available_targets();
  for (Target t : kConcreteTargets) {
    DofSettings s;
    s.target = t;
    if (std::find(avail.begin(), avail.end(), t) != avail.end()) {
      EXPECT_NO_THROW(DepthOfField{s});
    } else {
      EXPECT_THROW(DepthOfField{s}, std::invalid_argument);
    }
  }
  EXPECT_NE(best_target(), Target::Best);
}

// The test command's emulated runs (scripts/test.sh's Arm step, under qemu with a chosen CPU)
// name the targets that CPU must give, so a build or a dispatch that lost one fails instead of
// comparing fewer targets in silence. Skipped where BOKEH_EXPECT_TARGETS is unset.
TEST(Simd, TheTargetsTheTestCommandExpectsAreAvailable) {
  const char* expected = std::getenv("BOKEH_EXPECT_TARGETS");
  if (expected == nullptr) GTEST_SKIP() << "BOKEH_EXPECT_TARGETS is not set";
  std::string available;
  for (Target t : available_targets()) {
    if (!available.empty()) available += ' ';
    available += to_string(t);
  }
  EXPECT_EQ(available, expected);
}
