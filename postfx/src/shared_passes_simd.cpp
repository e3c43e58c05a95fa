// The passes every method shares (CoC, downsample, composite) as Highway SIMD, the same math
// as passes.h's reference; row tails shorter than a vector use the reference per pixel.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/shared_passes_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <vector>

#include "passes.h"

#include "simd/fetch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {

// Mirrors coc.glsl's cocPixel: NaN or negative depth takes the CoC of sky.
HWY_INLINE V CocPixel(const CocParams& p, V z) {
  const D d;
  const V maxc = hn::Set(d, p.u_maxCocPx);
  const V c = p.u_cocModel == 0
                  ? CocThinLensPx(z, hn::Set(d, p.u_scalePx), hn::Set(d, p.u_focusM), maxc)
                  : CocFocalRangePx(z, hn::Set(d, p.u_focusM), hn::Set(d, p.u_focalRangeM), maxc);
  const V sky = hn::Set(
      d, p.u_cocModel == 0 ? glsl::clamp(p.u_scalePx, -p.u_maxCocPx, p.u_maxCocPx) : p.u_maxCocPx);
  return hn::IfThenElse(hn::Ge(z, hn::Zero(d)), c, sky);
}

void CocRows(const CocParams& p, ConstImageView depth, ImageView coc, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int y = y0; y < y1; ++y) {
    const float* in = depth.row(y);
    float* out = coc.row(y);
    int x = 0;
    for (; x + n <= coc.width; x += n) hn::StoreU(CocPixel(p, hn::LoadU(d, in + x)), d, out + x);
    for (; x < coc.width; ++x) out[x] = ref::coc(p, in[x]);
  }
}

#if HWY_TARGET != HWY_SCALAR  // one lane: nothing to deinterleave, the reference runs
// downsample.glsl's 2x2 box over rows ya and yb of one plane, n output pixels from x, each
// full-res value through `value` (the colour sanitised, or the CoC from the depth).
template <class Value>
HWY_INLINE V Box(ConstImageView v, int ya, int yb, int x, const Value& value) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const float* ra = v.row(ya) + 2 * x;
  const float* rb = v.row(yb) + 2 * x;
  const V a0 = value(hn::LoadU(d, ra)), a1 = value(hn::LoadU(d, ra + n));
  const V b0 = value(hn::LoadU(d, rb)), b1 = value(hn::LoadU(d, rb + n));
  const V top = hn::Add(hn::ConcatEven(d, a1, a0), hn::ConcatOdd(d, a1, a0));
  const V bottom = hn::Add(hn::ConcatEven(d, b1, b0), hn::ConcatOdd(d, b1, b0));
  return hn::Mul(hn::Add(top, bottom), hn::Set(d, 0.25f));
}
#endif

void HalfCocRows(const CocParams& p, ConstImageView depth, ImageView half_coc, const RowRing& ring,
                 int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    float* out = half_coc.row(ring.slot(y));
#if HWY_TARGET != HWY_SCALAR
    const int ya = 2 * y, yb = std::min(2 * y + 1, depth.height - 1);
    for (; 2 * (x + n) <= depth.width; x += n)
      hn::StoreU(Box(depth, ya, yb, x, [&](V z) { return CocPixel(p, z); }), d, out + x);
#else
    (void)d;
    (void)n;
#endif
    for (; x < half_coc.width; ++x) out[x] = ref::half_coc(p, depth, x, y);
  }
}

void DownsampleRows(const ConstRgbView& color, const RgbView& half, const RowRing& ring, int y0,
                    int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    const int s = ring.slot(y);
#if HWY_TARGET != HWY_SCALAR
    const int ya = 2 * y, yb = std::min(2 * y + 1, color.height() - 1);
    for (; 2 * (x + n) <= color.width(); x += n)
      for (int ch = 0; ch < 3; ++ch)
        hn::StoreU(Box(color.c[ch], ya, yb, x, [](V v) { return SanitizeColor(v); }), d,
                   half.c[ch].row(s) + x);
#else
    (void)d;
    (void)n;
#endif
    for (; x < half.width(); ++x) ref::downsample(color, half, s, x, y);
  }
}

// The composite's upsampling is bilinear with fixed weights: a full-res row lies 0.25 or
// 0.75 of the way between two quarter-res rows, and full x = 2i takes 0.75 of h[i] and 0.25
// of h[i - 1] (x = 2i + 1 mirrors that). So per full-res row: blend the two quarter-res rows
// once, then double the result's width with two fixed lerps and an interleave.

// padded[1 + i] = lerp(top[i], bottom[i], fy), with the edge samples repeated either side.
void LerpRowsPadded(const float* top, const float* bottom, float fy, int hw,
                    std::vector<float>& padded) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const int vectors = (hw + n - 1) / n;
  padded.resize(static_cast<std::size_t>(vectors) * n + n + 2);
  const V f = hn::Set(d, fy);
  int i = 0;
  for (; i + n <= hw; i += n) {
    const V t = hn::LoadU(d, top + i), b = hn::LoadU(d, bottom + i);
    hn::StoreU(hn::MulAdd(f, hn::Sub(b, t), t), d, padded.data() + 1 + i);
  }
  for (; i < hw; ++i) padded[1 + i] = top[i] + fy * (bottom[i] - top[i]);
  padded[0] = padded[1];
  std::fill(padded.begin() + 1 + hw, padded.end(), padded[hw]);
}

void UpsampleRow(const std::vector<float>& padded, int hw, float* full) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V three_quarters = hn::Set(d, 0.75f), quarter = hn::Set(d, 0.25f);
  for (int i = 0; i < hw; i += n) {
    const float* p = padded.data() + i;
    const V l = hn::LoadU(d, p), c = hn::LoadU(d, p + 1), r = hn::LoadU(d, p + 2);
    const V even = hn::MulAdd(three_quarters, hn::Sub(c, l), l);
    const V odd = hn::MulAdd(quarter, hn::Sub(r, c), c);
    hn::StoreInterleaved2(even, odd, d, full + 2 * i);
  }
}

void CompositeRows(const CocParams& p, const ConstRgbView& color, ConstImageView depth,
                   const HalfRows& blurred, const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const int hw = blurred.width(), hh = blurred.height;
  const std::size_t up_size = static_cast<std::size_t>((hw + n - 1) / n) * n * 2;
  std::vector<float> padded, up[3] = {std::vector<float>(up_size), std::vector<float>(up_size),
                                      std::vector<float>(up_size)};
  const V one = hn::Set(d, 1.0f);
  for (int y = y0; y < y1; ++y) {
    // Quarter-res rows above and below this full-res row's centre, and the weight between.
    const int ky = (y & 1) ? 0 : -1;
    const int ra = std::clamp(y / 2 + ky, 0, hh - 1), rb = std::clamp(y / 2 + ky + 1, 0, hh - 1);
    const float fy = (y & 1) ? 0.25f : 0.75f;
    for (int ch = 0; ch < 3; ++ch) {
      LerpRowsPadded(blurred.color.c[ch].row(blurred.slot(ra)),
                     blurred.color.c[ch].row(blurred.slot(rb)), fy, hw, padded);
      UpsampleRow(padded, hw, up[ch].data());
    }
    int x = 0;
    for (; x + n <= out.width(); x += n) {
      const V a = DofBlendFactor(CocPixel(p, hn::LoadU(d, depth.row(y) + x)));
      const V keep = hn::Sub(one, a);
      for (int ch = 0; ch < 3; ++ch) {
        const V sharp = SanitizeColor(hn::LoadU(d, color.c[ch].row(y) + x));
        hn::StoreU(hn::MulAdd(hn::LoadU(d, up[ch].data() + x), a, hn::Mul(sharp, keep)), d,
                   out.c[ch].row(y) + x);
      }
    }
    for (; x < out.width(); ++x)
      for (int ch = 0; ch < 3; ++ch)
        out.c[ch].at(x, y) = glsl::mix(glsl::sanitizeColor(color.c[ch].at(x, y)), up[ch][x],
                                       glsl::dofBlendFactor(ref::coc(p, depth.at(x, y))));
  }
}

const SharedKernels kSharedTable{CocRows, HalfCocRows, DownsampleRows, CompositeRows};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "simd/targets.h"
namespace postfx {

const SharedKernels* simd_shared_kernels(std::int64_t target) {
  return pick_simd_table<SharedKernels>(target, POSTFX_SIMD_TABLES(kSharedTable));
}

std::int64_t simd_supported_targets() {
  return hwy::SupportedTargets();
}

}  // namespace postfx
#endif  // HWY_ONCE
