// Poisson's gather as Highway SIMD: the same math as poisson.glsl through poisson.h's
// reference, vectorised across a row's pixels; row tails use the reference per pixel.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "methods/poisson/poisson_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <optional>

#include "methods/poisson/poisson.h"

#include "simd/fetch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {

// Bilinear fetch at (x + l + ox_l, y + oy_l): loads when every lane's integer offsets agree
// and stay inside the image, gathers otherwise. The plan holds the scalars; its vectors, the
// fractions and (when gathering) the four corners' flat indices, are the caller's.
struct Bilinear {
  bool loads;
  std::ptrdiff_t base0, base1;  // loads: flat index of the top-left sample, rows y0 and y1
};
struct BilinearVectors {  // not a struct of vectors, which SVE forbids: references to them
  V& fx;
  V& fy;
  VI &i00, &i01, &i10, &i11;  // gathers
};
// Rows are clamped to the image (h rows), then found in the planes through `ring`; row_at
// looks the loads' rows up with both folded in.
HWY_INLINE Bilinear PlanBilinear(V offx, V offy, int x, int y, int w, int h, std::ptrdiff_t stride,
                                 const RowRing& ring, const RowOffsets& row_at,
                                 const BilinearVectors& v) {
  const D d;
  const DI di;
  const int n = static_cast<int>(hn::Lanes(d));
  VI kx, ky;
  const Spread ox = SplitOffsets(offx, kx, v.fx), oy = SplitOffsets(offy, ky, v.fy);
  const int x0 = x + ox.kmin;
  Bilinear b;
  b.loads = ox.spread == 0 && oy.spread == 0 && x0 >= 0 && x0 + 1 + n <= w;
  if (b.loads) {
    b.base0 = row_at(y + oy.kmin) + x0;
    b.base1 = row_at(y + oy.kmin + 1) + x0;
  } else {
    const VI ix = hn::Add(hn::Iota(di, x), kx), iy = hn::Add(hn::Set(di, y), ky);
    const VI s = hn::Set(di, static_cast<int>(stride));
    const VI c0 = ClampIndex(ix, w), c1 = ClampIndex(hn::Add(ix, hn::Set(di, 1)), w);
    const VI r0 = hn::Mul(RingSlot(ring, ClampIndex(iy, h)), s),
             r1 = hn::Mul(RingSlot(ring, ClampIndex(hn::Add(iy, hn::Set(di, 1)), h)), s);
    v.i00 = hn::Add(r0, c0);
    v.i01 = hn::Add(r0, c1);
    v.i10 = hn::Add(r1, c0);
    v.i11 = hn::Add(r1, c1);
  }
  return b;
}
HWY_INLINE V SampleBilinear(const float* plane, const Bilinear& b, const BilinearVectors& v) {
  const D d;
  V a0, b0, a1, b1;
  if (b.loads) {
    a0 = hn::LoadU(d, plane + b.base0);
    b0 = hn::LoadU(d, plane + b.base0 + 1);
    a1 = hn::LoadU(d, plane + b.base1);
    b1 = hn::LoadU(d, plane + b.base1 + 1);
  } else {
    a0 = hn::GatherIndex(d, plane, v.i00);
    b0 = hn::GatherIndex(d, plane, v.i01);
    a1 = hn::GatherIndex(d, plane, v.i10);
    b1 = hn::GatherIndex(d, plane, v.i11);
  }
  const V top = hn::MulAdd(v.fx, hn::Sub(b0, a0), a0);
  const V bottom = hn::MulAdd(v.fx, hn::Sub(b1, a1), a1);
  return hn::MulAdd(v.fy, hn::Sub(bottom, top), top);
}

void PoissonRows(const PoissonParams& p, const HalfRows& half, const RgbView& out, int out_row0,
                 int y0, int y1) {
  const D d;
  const DI di;
  const int n = static_cast<int>(hn::Lanes(d));
  const ConstRgbView& in = half.color;
  const ConstImageView coc = half.coc;
  const bool simd =
      SameLayout(in.c[0], coc) && SameLayout(in.c[1], coc) && SameLayout(in.c[2], coc);
  const V one = hn::Set(d, 1.0f);
  const int vec_end = simd ? coc.width / n * n : 0;
  std::optional<RowOffsets> row_at;  // the rows read by the next kMaxRows output rows
  for (int y = y0; y < y1; ++y) {
    if ((y - y0) % RowOffsets::kMaxRows == 0)
      row_at.emplace(half.ring, half.height, coc.stride, y, std::min(y1, y + RowOffsets::kMaxRows));
    for (int x = 0; x < vec_end; x += n) {
      const V centre = hn::LoadU(d, coc.row(half.slot(y)) + x);
      const V r = CocRadiusQuarterRes(centre);
      V sum0 = hn::Zero(d), sum1 = hn::Zero(d), sum2 = hn::Zero(d), wsum = hn::Zero(d);
      for (int i = 0; i < p.count; ++i) {
        V fx, fy;
        // Set by the plan when it gathers; zeroed so that no path reads an unset vector.
        VI i00 = hn::Zero(di), i01 = i00, i10 = i00, i11 = i00;
        const BilinearVectors v{fx, fy, i00, i01, i10, i11};
        const Bilinear b =
            PlanBilinear(hn::Mul(hn::Set(d, p.px[i]), r), hn::Mul(hn::Set(d, p.py[i]), r), x, y,
                         coc.width, half.height, coc.stride, half.ring, *row_at, v);
        V w = one;
        if (p.depth_aware) {  // mirrors poisson.glsl's poissonSampleWeight
          const V s_coc = SampleBilinear(coc.data, b, v);
          const V radius = CocRadiusQuarterRes(s_coc);
          const V full = hn::Max(radius, one);
          const V dist = hn::Mul(hn::Set(d, p.length[i]), r);
          const V reach =
              hn::Min(hn::Max(hn::Add(hn::Sub(radius, dist), hn::Set(d, 0.5f)), hn::Zero(d)), one);
          // mix(1, full, reach) as GLM computes it: 1 * (1 - reach) + full * reach.
          const V front = hn::MulAdd(full, reach, hn::Sub(one, reach));
          w = hn::IfThenElse(hn::Lt(s_coc, centre), front, full);
        }
        sum0 = hn::MulAdd(w, SampleBilinear(in.c[0].data, b, v), sum0);
        sum1 = hn::MulAdd(w, SampleBilinear(in.c[1].data, b, v), sum1);
        sum2 = hn::MulAdd(w, SampleBilinear(in.c[2].data, b, v), sum2);
        wsum = hn::Add(wsum, w);
      }
      hn::StoreU(hn::Div(sum0, wsum), d, out.c[0].row(y - out_row0) + x);
      hn::StoreU(hn::Div(sum1, wsum), d, out.c[1].row(y - out_row0) + x);
      hn::StoreU(hn::Div(sum2, wsum), d, out.c[2].row(y - out_row0) + x);
    }
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = vec_end; x < coc.width; ++x) ref::poisson(p, half, out, out_row0, x, y);
  }
}

const PoissonKernels kPoissonTable{PoissonRows};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "simd/targets.h"
namespace postfx {

const PoissonKernels* poisson_simd_kernels(std::int64_t target) {
  return pick_simd_table<PoissonKernels>(target, POSTFX_SIMD_TABLES(kPoissonTable));
}

}  // namespace postfx
#endif  // HWY_ONCE
