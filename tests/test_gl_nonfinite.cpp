// Non-finite and extreme inputs on the GL path (every method and preset, as GL 4.5 compute
// shaders on headless EGL): a NaN, +-inf or float-max colour pixel, or a NaN, -inf or negative
// depth, gives finite output everywhere, and every pixel beyond the blur's reach is as in the
// clean frame's run. The CPU paths' twin is test_nonfinite.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "gl_test_context.h"
#include "postfx/dof.h"
#include "postfx_gl/dof_gl.h"

namespace {

using postfx::DofSettings;
using postfx::Plane;
using postfx::RgbImage;

constexpr int kW = 96, kH = 64;
constexpr int kBadX = 47, kBadY = 31;
constexpr float kMaxCoc = 16.0f;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kFloatMax = std::numeric_limits<float>::max();
// Chebyshev reach of one pixel into the output: the largest gather radius (half the clamped
// CoC diameter), the 2x2 downsample and the bilinear upsample.
constexpr int kReach = static_cast<int>(kMaxCoc / 2) + 4;
// The same shader on the same inputs gives the same bits; the slack is for a GPU free to
// reassociate (llvmpipe does not).
constexpr float kFarTolerance = 1e-5f;

RgbImage random_color(unsigned seed) {
  RgbImage c(kW, kH);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 4.0f);
  for (auto& p : c.c)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) p.at(x, y) = u(rng);
  return c;
}

// 0.5 m to 20 m across the frame under a band of sky: every CoC sign and the clamp.
Plane varied_depth() {
  Plane d(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) d.at(x, y) = y < 6 ? kInf : 0.5f + 19.5f * x / kW;
  return d;
}

// One chain per preset, its shaders built once, run on each frame.
RgbImage run(postfx_gl::GlDepthOfField& dof, const RgbImage& color, const Plane& depth) {
  RgbImage out(kW, kH);
  dof.apply(color.view(), depth.view(), out.view());
  return out;
}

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
void for_every_preset(F f) {
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::Preset& preset : m->presets) {
      SCOPED_TRACE(m->name + " " + preset.name);
      DofSettings s;
      s.coc.lens = {50.0f, 1.4f, 3.0f, 36.0f};
      s.coc.max_coc_px = kMaxCoc;
      postfx_gl::GlDepthOfField dof(postfx::with_preset(s, *m, preset));
      f(dof);
    }
}

TEST(GlNonFinite, BadColourPixelStaysLocalAndOutputIsFinite) {
  REQUIRE_GL_CONTEXT();
  const RgbImage color = random_color(21);
  const Plane depth = varied_depth();
  int checked = 0;
  for_every_preset([&](postfx_gl::GlDepthOfField& dof) {
    const RgbImage clean = run(dof, color, depth);
    ASSERT_EQ(compare(clean, clean).non_finite, 0);
    for (float bad : {kNaN, kInf, -kInf, kFloatMax, -kFloatMax}) {
      SCOPED_TRACE("colour " + std::to_string(bad));
      RgbImage dirty = random_color(21);
      // One channel bad, and (one pixel over) all three.
      dirty.c[1].at(kBadX, kBadY) = bad;
      for (int ch = 0; ch < 3; ++ch) dirty.c[ch].at(kBadX + 1, kBadY) = bad;
      const Damage d = compare(run(dof, dirty, depth), clean);
      EXPECT_EQ(d.non_finite, 0);
      EXPECT_EQ(d.changed_far, 0);
      ++checked;
    }
  });
  EXPECT_GE(checked, 5 * 9);
}

TEST(GlNonFinite, BadDepthPixelStaysLocalAndOutputIsFinite) {
  REQUIRE_GL_CONTEXT();
  const RgbImage color = random_color(22);
  const Plane depth = varied_depth();
  for_every_preset([&](postfx_gl::GlDepthOfField& dof) {
    const RgbImage clean = run(dof, color, depth);
    for (float bad : {kNaN, -kNaN, -1.0f, -kInf, -0.0f, 0.0f}) {
      SCOPED_TRACE("depth " + std::to_string(bad));
      Plane dirty = varied_depth();
      dirty.at(kBadX, kBadY) = bad;
      dirty.at(kBadX + 1, kBadY) = bad;
      const Damage d = compare(run(dof, color, dirty), clean);
      EXPECT_EQ(d.non_finite, 0);
      EXPECT_EQ(d.changed_far, 0);
    }
  });
}

// Nothing but bad values; depth at the focus distance (in focus: the input comes back); at the
// focal length (the largest near CoC) and sky everywhere: finite.
TEST(GlNonFinite, AllBadFramesAndDepthAtFocusAtTheFocalLengthAndSky) {
  REQUIRE_GL_CONTEXT();
  const RgbImage color = random_color(23);
  auto non_finite = [](const RgbImage& out) {
    int n = 0;
    for (const auto& p : out.c)
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) n += std::isfinite(p.at(x, y)) ? 0 : 1;
    return n;
  };
  auto constant = [](float v) {
    Plane d(kW, kH);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) d.at(x, y) = v;
    return d;
  };
  for_every_preset([&](postfx_gl::GlDepthOfField& dof) {
    for (float bad : {kNaN, kInf, -kInf, kFloatMax}) {
      RgbImage all_bad(kW, kH);
      for (auto& p : all_bad.c)
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x) p.at(x, y) = bad;
      EXPECT_EQ(non_finite(run(dof, all_bad, constant(kNaN))), 0) << "colour " << bad;
    }
    const RgbImage in_focus = run(dof, color, constant(3.0f));
    double worst = 0;
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
          worst = std::max(
              worst, static_cast<double>(std::abs(in_focus.c[ch].at(x, y) - color.c[ch].at(x, y))));
    EXPECT_LE(worst, 1e-5) << "depth at the focus distance";
    for (float z : {0.05f, kInf})
      EXPECT_EQ(non_finite(run(dof, color, constant(z))), 0) << "depth " << z;
  });
}

}  // namespace
