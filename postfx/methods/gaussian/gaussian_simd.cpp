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
HWY_INLINE void AccumulateSplit(V& c0, V& c1, V& c2, V w, V f, const float* p0, const float* p1,
                                const float* p2, std::ptrdiff_t a, std::ptrdiff_t b) {
  const D d;
  const V wb = hn::Mul(w, f), wa = hn::Sub(w, wb);
  c0 = hn::MulAdd(wb, hn::LoadU(d, p0 + b), hn::MulAdd(wa, hn::LoadU(d, p0 + a), c0));
  c1 = hn::MulAdd(wb, hn::LoadU(d, p1 + b), hn::MulAdd(wa, hn::LoadU(d, p1 + a), c1));
  c2 = hn::MulAdd(wb, hn::LoadU(d, p2 + b), hn::MulAdd(wa, hn::LoadU(d, p2 + a), c2));
}

// Tap i of the x pass (radius r at the vector's pixels) into one set of accumulators.
HWY_INLINE void GaussXTap(const GaussParams& p, int i, V r, int x, int w, const float* r0,
                          const float* r1, const float* r2, V& c0, V& c1, V& c2) {
  const D d;
  const V wt = hn::Set(d, p.weights[i]);
  VI k;
  V f;
  const RowFetch plan = PlanRow(hn::Mul(hn::Set(d, p.offsets[i]), r), x, w, k, f);
  if (HWY_LIKELY(plan.fast)) {
    AccumulateSplit(c0, c1, c2, wt, f, r0, r1, r2, plan.a, plan.b);
  } else {
    c0 = hn::MulAdd(wt, FetchRow(r0, plan, k, f), c0);
    c1 = hn::MulAdd(wt, FetchRow(r1, plan, k, f), c1);
    c2 = hn::MulAdd(wt, FetchRow(r2, plan, k, f), c2);
  }
}

// Tap i of the y pass, the same way down the columns.
HWY_INLINE void GaussYTap(const GaussParams& p, int i, V r, int x, int y, int h,
                          std::ptrdiff_t stride, const RowRing& ring, const RowOffsets& row_at,
                          const float* p0, const float* p1, const float* p2, V& c0, V& c1, V& c2) {
  const D d;
  const V wt = hn::Set(d, p.weights[i]);
  VI k;
  V f;
  const ColFetch plan =
      PlanCol(hn::Mul(hn::Set(d, p.offsets[i]), r), x, y, h, stride, ring, row_at, k, f);
  if (HWY_LIKELY(plan.fast)) {
    AccumulateSplit(c0, c1, c2, wt, f, p0, p1, p2, plan.rows[0], plan.rows[1]);
  } else {
    c0 = hn::MulAdd(wt, FetchCol(p0, plan, k, f), c0);
    c1 = hn::MulAdd(wt, FetchCol(p1, plan, k, f), c1);
    c2 = hn::MulAdd(wt, FetchCol(p2, plan, k, f), c2);
  }
}

void GaussXRows(const GaussParams& p, const HalfRows& half, const RgbView& out, const RowRing& ring,
                int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = half.width();
  for (int y = y0; y < y1; ++y) {
    const int in_y = half.slot(y);
    const float* r0 = half.color.c[0].row(in_y);
    const float* r1 = half.color.c[1].row(in_y);
    const float* r2 = half.color.c[2].row(in_y);
    const float* coc = half.coc.row(in_y);
    int x = 0;
    for (; x + n <= w; x += n) {
      const V r = CocRadiusQuarterRes(hn::LoadU(d, coc + x));
      V e0 = hn::Zero(d), e1 = e0, e2 = e0, o0 = e0, o1 = e0, o2 = e0;  // even and odd taps
      int i = 0;
      for (; i + 1 < p.taps; i += 2) {
        GaussXTap(p, i, r, x, w, r0, r1, r2, e0, e1, e2);
        GaussXTap(p, i + 1, r, x, w, r0, r1, r2, o0, o1, o2);
      }
      if (i < p.taps) GaussXTap(p, i, r, x, w, r0, r1, r2, e0, e1, e2);
      const int s = ring.slot(y);
      hn::StoreU(hn::Add(e0, o0), d, out.c[0].row(s) + x);
      hn::StoreU(hn::Add(e1, o1), d, out.c[1].row(s) + x);
      hn::StoreU(hn::Add(e2, o2), d, out.c[2].row(s) + x);
    }
    for (; x < w; ++x) ref::gauss(p, half.color, half.ring, half, out, ring.slot(y), x, y, true);
  }
}

void GaussYRows(const GaussParams& p, const ConstRgbView& in, const RowRing& ring,
                const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const bool simd = SameLayout(in.c[0], in.c[1]) && SameLayout(in.c[0], in.c[2]);
  const std::ptrdiff_t stride = in.c[0].stride;
  const int h = half.height, w = half.width();
  const float* p0 = in.c[0].data;
  const float* p1 = in.c[1].data;
  const float* p2 = in.c[2].data;
  const int vec_end = simd ? w / n * n : 0;
  const RowOffsets row_at(ring, h, stride);
  for (int y = y0; y < y1; ++y) {
    const float* coc = half.coc.row(half.slot(y));
    for (int x = 0; x < vec_end; x += n) {
      const V r = CocRadiusQuarterRes(hn::LoadU(d, coc + x));
      V e0 = hn::Zero(d), e1 = e0, e2 = e0, o0 = e0, o1 = e0, o2 = e0;  // even and odd taps
      int i = 0;
      for (; i + 1 < p.taps; i += 2) {
        GaussYTap(p, i, r, x, y, h, stride, ring, row_at, p0, p1, p2, e0, e1, e2);
        GaussYTap(p, i + 1, r, x, y, h, stride, ring, row_at, p0, p1, p2, o0, o1, o2);
      }
      if (i < p.taps) GaussYTap(p, i, r, x, y, h, stride, ring, row_at, p0, p1, p2, e0, e1, e2);
      hn::StoreU(hn::Add(e0, o0), d, out.c[0].row(y - out_row0) + x);
      hn::StoreU(hn::Add(e1, o1), d, out.c[1].row(y - out_row0) + x);
      hn::StoreU(hn::Add(e2, o2), d, out.c[2].row(y - out_row0) + x);
    }
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = vec_end; x < w; ++x) ref::gauss(p, in, ring, half, out, y - out_row0, x, y, false);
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
