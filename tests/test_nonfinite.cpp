// Non-finite and extreme inputs to DepthOfField on every method, every preset and every target:
// a NaN, +-inf or float-max colour pixel, or a NaN or negative depth, gives finite output
// everywhere and leaves every pixel beyond the blur's reach bit for bit as in the clean frame.
// The shared passes sanitise (downsample and composite for colour, CoC for depth), so every
// method inherits it; golden_tests checks that finite frames keep their bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "postfx/dof.h"
#include "test_util.h"

using namespace postfx;

namespace {

constexpr int kW = 96, kH = 64;
constexpr int kBadX = 47, kBadY = 31;
constexpr float kMaxCoc = 16.0f;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kFloatMax = std::numeric_limits<float>::max();

// Reach of one pixel's value into the output, full-res pixels (Chebyshev): the largest gather
// radius (half the clamped CoC diameter), the 2x2 downsample and the bilinear upsample.
constexpr int kReach = static_cast<int>(kMaxCoc / 2) + 4;

DofSettings settings_for(const MethodInfo& m, const Preset& preset, Target t) {
  DofSettings s;
  s.coc.lens = ThinLens{50, 1.4f, 3.0f, 36};
  s.coc.max_coc_px = kMaxCoc;
  s.target = t;
  s.threads = 1;
  return with_preset(s, m, preset);
}

RgbImage run(const DofSettings& s, const RgbImage& color, const Plane& depth) {
  DepthOfField dof(s);
  RgbImage out(color.width(), color.height());
  dof.apply(color.view(), depth.view(), out.view());
  return out;
}

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  return b;
}

// A SIMD method may choose its code path per vector of pixels from their CoCs (a bad depth's
// CoC differs from its neighbours'), which moves float rounding but nothing more: pixels
// beyond the reach may differ by rounding (colour is in [0, 4)), never by a blurred value.
constexpr float kFarTolerance = 1e-5f;

// Counts non-finite output values and values that differ from `clean` farther than kReach
// from the bad pixel.
struct Damage {
  int non_finite = 0, changed_far = 0;
};
Damage compare(const RgbImage& out, const RgbImage& clean) {
  Damage d;
  for (int ch = 0; ch < 3; ++ch)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const float v = out.c[ch].at(x, y);
        if (!std::isfinite(v)) ++d.non_finite;
        const bool far = std::abs(x - kBadX) > kReach || std::abs(y - kBadY) > kReach;
        if (far && !(std::abs(v - clean.c[ch].at(x, y)) <= kFarTolerance)) ++d.changed_far;
      }
  return d;
}

template <typename F>
void for_every_configuration(F f) {
  for (const MethodInfo* m : methods())
    for (const Preset& preset : m->presets)
      for (Target t : available_targets()) {
        SCOPED_TRACE(m->name + " " + preset.name + " " + to_string(t));
        f(settings_for(*m, preset, t));
      }
}

// Depth from 0.5 m to 20 m across the frame with a sky band: every CoC sign and the clamp.
Plane varied_depth() {
  Plane d(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) d.at(x, y) = y < 6 ? kInf : 0.5f + 19.5f * x / kW;
  return d;
}

}  // namespace

TEST(NonFinite, BadColourPixelStaysLocalAndOutputIsFinite) {
  const RgbImage color = testutil::random_color(kW, kH, 11);
  const Plane depth = varied_depth();
  int checked = 0;
  for_every_configuration([&](const DofSettings& s) {
    const RgbImage clean = run(s, color, depth);
    for (float bad : {kNaN, kInf, -kInf, kFloatMax, -kFloatMax}) {
      SCOPED_TRACE("colour " + std::to_string(bad));
      RgbImage dirty = testutil::random_color(kW, kH, 11);
      // One channel bad, and (one pixel over) all three: engines produce both.
      dirty.c[1].at(kBadX, kBadY) = bad;
      for (int ch = 0; ch < 3; ++ch) dirty.c[ch].at(kBadX + 1, kBadY) = bad;
      const Damage d = compare(run(s, dirty, depth), clean);
      EXPECT_EQ(d.non_finite, 0);
      EXPECT_EQ(d.changed_far, 0);
      ++checked;
    }
  });
  EXPECT_GE(checked, 5 * 9);  // three methods of three presets at least, on the scalar target
}

TEST(NonFinite, BadDepthPixelStaysLocalAndOutputIsFinite) {
  const RgbImage color = testutil::random_color(kW, kH, 12);
  const Plane depth = varied_depth();
  for_every_configuration([&](const DofSettings& s) {
    const RgbImage clean = run(s, color, depth);
    for (float bad : {kNaN, -kNaN, -1.0f, -kInf, -0.0f, 0.0f}) {
      SCOPED_TRACE("depth " + std::to_string(bad));
      Plane dirty = varied_depth();
      dirty.at(kBadX, kBadY) = bad;
      dirty.at(kBadX + 1, kBadY) = bad;
      const Damage d = compare(run(s, color, dirty), clean);
      EXPECT_EQ(d.non_finite, 0);
      EXPECT_EQ(d.changed_far, 0);
    }
  });
}

TEST(NonFinite, FrameOfNothingButBadValuesGivesFiniteOutput) {
  for_every_configuration([&](const DofSettings& s) {
    for (float bad : {kNaN, kInf, -kInf, kFloatMax}) {
      RgbImage color(kW, kH);
      for (auto& p : color.c)
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x) p.at(x, y) = bad;
      const Plane depth = testutil::constant_plane(kW, kH, kNaN);
      const RgbImage out = run(s, color, depth);
      int non_finite = 0;
      for (const auto& p : out.c)
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x) non_finite += std::isfinite(p.at(x, y)) ? 0 : 1;
      EXPECT_EQ(non_finite, 0) << "colour " << bad;
    }
  });
}

// Depth exactly at the focus distance is in focus: the output is the input, bit for bit. At
// the focal length (the lens's own plane, the largest near CoC) and sky everywhere, finite.
TEST(NonFinite, DepthAtFocusAtTheFocalLengthAndSkyEverywhere) {
  const RgbImage color = testutil::random_color(kW, kH, 13);
  for_every_configuration([&](const DofSettings& s) {
    const RgbImage in_focus = run(s, color, testutil::constant_plane(kW, kH, 3.0f));
    int differ = 0;
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
          differ += bits(in_focus.c[ch].at(x, y)) != bits(color.c[ch].at(x, y)) ? 1 : 0;
    EXPECT_EQ(differ, 0) << "depth at the focus distance";
    for (float z : {0.05f, kInf}) {
      const RgbImage out = run(s, color, testutil::constant_plane(kW, kH, z));
      int non_finite = 0;
      double mean_abs_change = 0;
      for (int ch = 0; ch < 3; ++ch)
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x) {
            non_finite += std::isfinite(out.c[ch].at(x, y)) ? 0 : 1;
            mean_abs_change += std::abs(out.c[ch].at(x, y) - color.c[ch].at(x, y));
          }
      EXPECT_EQ(non_finite, 0) << "depth " << z;
      // Both are out of focus: the output really is blurred, not passed through.
      EXPECT_GT(mean_abs_change / (3.0 * kW * kH), 0.05) << "depth " << z;
    }
  });
}
