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

void CocRows(const CocParams& p, ConstImageView depth, ImageView coc, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V scale = hn::Set(d, p.u_scalePx), focus = hn::Set(d, p.u_focusM),
          range = hn::Set(d, p.u_focalRangeM), maxc = hn::Set(d, p.u_maxCocPx);
  // coc.glsl's CoC for NaN or negative depth, that of sky.
  const V sky = hn::Set(
      d, p.u_cocModel == 0 ? glsl::clamp(p.u_scalePx, -p.u_maxCocPx, p.u_maxCocPx) : p.u_maxCocPx);
  for (int y = y0; y < y1; ++y) {
    const float* in = depth.row(y);
    float* out = coc.row(y);
    int x = 0;
    for (; x + n <= coc.width; x += n) {
      const V z = hn::LoadU(d, in + x);
      const V c = p.u_cocModel == 0 ? CocThinLensPx(z, scale, focus, maxc)
                                    : CocFocalRangePx(z, focus, range, maxc);
      hn::StoreU(hn::IfThenElse(hn::Ge(z, hn::Zero(d)), c, sky), d, out + x);
    }
    for (; x < coc.width; ++x) out[x] = ref::coc(p, in[x]);
  }
}

void DownsampleRows(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                    ImageView half_coc, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V quarter = hn::Set(d, 0.25f);
  for (int y = y0; y < y1; ++y) {
    const int ya = 2 * y, yb = std::min(2 * y + 1, coc.height - 1);
    int x = 0;
#if HWY_TARGET != HWY_SCALAR  // one lane: nothing to deinterleave
    for (; 2 * (x + n) <= coc.width; x += n) {
      // downsample.glsl sanitises colour, not the CoC (finite from the CoC pass).
      auto box = [&](ConstImageView v, bool colour) {
        const float* ra = v.row(ya) + 2 * x;
        const float* rb = v.row(yb) + 2 * x;
        const auto load = [&](const float* at) {
          const V raw = hn::LoadU(d, at);
          return colour ? SanitizeColor(raw) : raw;
        };
        const V a0 = load(ra), a1 = load(ra + n);
        const V b0 = load(rb), b1 = load(rb + n);
        const V top = hn::Add(hn::ConcatEven(d, a1, a0), hn::ConcatOdd(d, a1, a0));
        const V bottom = hn::Add(hn::ConcatEven(d, b1, b0), hn::ConcatOdd(d, b1, b0));
        return hn::Mul(hn::Add(top, bottom), quarter);
      };
      for (int ch = 0; ch < 3; ++ch) hn::StoreU(box(color.c[ch], true), d, half.c[ch].row(y) + x);
      hn::StoreU(box(coc, false), d, half_coc.row(y) + x);
    }
#else
    (void)n;
    (void)quarter;
    (void)ya;
    (void)yb;
#endif
    for (; x < half_coc.width; ++x) ref::downsample(color, coc, half, half_coc, x, y);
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

void CompositeRows(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                   const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const int hw = blurred.c[0].width, hh = blurred.c[0].height;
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
      LerpRowsPadded(blurred.c[ch].row(ra), blurred.c[ch].row(rb), fy, hw, padded);
      UpsampleRow(padded, hw, up[ch].data());
    }
    int x = 0;
    for (; x + n <= coc.width; x += n) {
      const V a = DofBlendFactor(hn::LoadU(d, coc.row(y) + x));
      const V keep = hn::Sub(one, a);
      for (int ch = 0; ch < 3; ++ch) {
        const V sharp = SanitizeColor(hn::LoadU(d, color.c[ch].row(y) + x));
        hn::StoreU(hn::MulAdd(hn::LoadU(d, up[ch].data() + x), a, hn::Mul(sharp, keep)), d,
                   out.c[ch].row(y) + x);
      }
    }
    for (; x < coc.width; ++x)
      for (int ch = 0; ch < 3; ++ch)
        out.c[ch].at(x, y) = glsl::mix(glsl::sanitizeColor(color.c[ch].at(x, y)), up[ch][x],
                                       glsl::dofBlendFactor(coc.at(x, y)));
  }
}

const SharedKernels kSharedTable{CocRows, DownsampleRows, CompositeRows};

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
