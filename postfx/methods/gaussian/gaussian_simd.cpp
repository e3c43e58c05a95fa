// The separable Gaussian's two passes as Highway SIMD: the same math as gaussian.glsl through
// gaussian.h's reference, vectorised across a row's pixels; row tails use the reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "methods/gaussian/gaussian_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "methods/gaussian/gaussian.h"

#include "simd/fetch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {

// Gaussian: one weight per tap. In the fast case the interpolation moves into the weight,
// w (a + f (b - a)) = (w - w f) a + (w f) b, computed once per tap for all three channels.
// Even and odd taps accumulate apart to keep the FMA chains short.
struct Rgb {
  V c0, c1, c2;
};
HWY_INLINE void AccumulateSplit(Rgb& acc, V w, V f, const float* p0, const float* p1,
                                const float* p2, std::ptrdiff_t a, std::ptrdiff_t b) {
  const D d;
  const V wb = w * f, wa = w - wb;
  acc.c0 = hn::MulAdd(wb, hn::LoadU(d, p0 + b), hn::MulAdd(wa, hn::LoadU(d, p0 + a), acc.c0));
  acc.c1 = hn::MulAdd(wb, hn::LoadU(d, p1 + b), hn::MulAdd(wa, hn::LoadU(d, p1 + a), acc.c1));
  acc.c2 = hn::MulAdd(wb, hn::LoadU(d, p2 + b), hn::MulAdd(wa, hn::LoadU(d, p2 + a), acc.c2));
}
HWY_INLINE Rgb ZeroRgb() {
  const D d;
  return {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
}

void GaussXRows(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = coc.width;
  for (int y = y0; y < y1; ++y) {
    const float* r0 = in.c[0].row(y);
    const float* r1 = in.c[1].row(y);
    const float* r2 = in.c[2].row(y);
    int x = 0;
    for (; x + n <= w; x += n) {
      const V r = CocRadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      Rgb acc[2] = {ZeroRgb(), ZeroRgb()};
      for (int i = 0; i < p.taps; ++i) {
        Rgb& a = acc[i & 1];
        const V wt = hn::Set(d, p.weights[i]);
        const RowFetch f = PlanRow(hn::Set(d, p.offsets[i]) * r, x, w);
        if (HWY_LIKELY(f.fast)) {
          AccumulateSplit(a, wt, f.o.f, r0, r1, r2, f.a, f.b);
        } else {
          a.c0 = hn::MulAdd(wt, FetchRow(r0, f), a.c0);
          a.c1 = hn::MulAdd(wt, FetchRow(r1, f), a.c1);
          a.c2 = hn::MulAdd(wt, FetchRow(r2, f), a.c2);
        }
      }
      hn::StoreU(acc[0].c0 + acc[1].c0, d, out.c[0].row(y) + x);
      hn::StoreU(acc[0].c1 + acc[1].c1, d, out.c[1].row(y) + x);
      hn::StoreU(acc[0].c2 + acc[1].c2, d, out.c[2].row(y) + x);
    }
    for (; x < w; ++x) ref::gauss(p, in, coc, out, x, y, true);
  }
}

void GaussYRows(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const bool simd = SameLayout(in.c[0], in.c[1]) && SameLayout(in.c[0], in.c[2]);
  const std::ptrdiff_t stride = in.c[0].stride;
  const int h = coc.height;
  const float* p0 = in.c[0].data;
  const float* p1 = in.c[1].data;
  const float* p2 = in.c[2].data;
  const int vec_end = simd ? coc.width / n * n : 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < vec_end; x += n) {
      const V r = CocRadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      Rgb acc[2] = {ZeroRgb(), ZeroRgb()};
      for (int i = 0; i < p.taps; ++i) {
        Rgb& a = acc[i & 1];
        const V wt = hn::Set(d, p.weights[i]);
        const ColFetch f = PlanCol(hn::Set(d, p.offsets[i]) * r, x, y, h, stride);
        if (HWY_LIKELY(f.fast)) {
          AccumulateSplit(a, wt, f.o.f, p0, p1, p2, f.rows[0], f.rows[1]);
        } else {
          a.c0 = hn::MulAdd(wt, FetchCol(p0, f), a.c0);
          a.c1 = hn::MulAdd(wt, FetchCol(p1, f), a.c1);
          a.c2 = hn::MulAdd(wt, FetchCol(p2, f), a.c2);
        }
      }
      hn::StoreU(acc[0].c0 + acc[1].c0, d, out.c[0].row(y) + x);
      hn::StoreU(acc[0].c1 + acc[1].c1, d, out.c[1].row(y) + x);
      hn::StoreU(acc[0].c2 + acc[1].c2, d, out.c[2].row(y) + x);
    }
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = vec_end; x < coc.width; ++x) ref::gauss(p, in, coc, out, x, y, false);
  }
}

const GaussianKernels kGaussianTable{GaussXRows, GaussYRows};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "simd/targets.h"
namespace postfx {

const GaussianKernels* gaussian_simd_kernels(std::int64_t target) {
  return pick_simd_table<GaussianKernels>(target, POSTFX_SIMD_TABLES(kGaussianTable));
}

}  // namespace postfx
#endif  // HWY_ONCE
