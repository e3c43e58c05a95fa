// Poisson's gather as Highway SIMD: the same math as poisson.glsl through poisson.h's
// reference, vectorised across a row's pixels; row tails use the reference per pixel.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "methods/poisson/poisson_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "methods/poisson/poisson.h"

#include "simd/fetch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {

// Bilinear fetch at (x + l + ox_l, y + oy_l): loads when every lane's integer offsets agree
// and stay inside the image, gathers otherwise.
struct Bilinear {
  Offsets ox, oy;
  bool loads;
  std::ptrdiff_t base0, base1;  // loads: flat index of the top-left sample, rows y0 and y1
  VI i00, i01, i10, i11;        // gathers
};
HWY_INLINE Bilinear PlanBilinear(V offx, V offy, int x, int y, int w, int h,
                                 std::ptrdiff_t stride) {
  const D d;
  const DI di;
  const int n = static_cast<int>(hn::Lanes(d));
  Bilinear b;
  b.ox = SplitOffsets(offx);
  b.oy = SplitOffsets(offy);
  const int x0 = x + b.ox.kmin;
  b.loads = b.ox.spread == 0 && b.oy.spread == 0 && x0 >= 0 && x0 + 1 + n <= w;
  if (b.loads) {
    const int y0 = std::clamp(y + b.oy.kmin, 0, h - 1),
              y1 = std::clamp(y + b.oy.kmin + 1, 0, h - 1);
    b.base0 = y0 * stride + x0;
    b.base1 = y1 * stride + x0;
  } else {
    const VI ix = hn::Iota(di, x) + b.ox.k, iy = hn::Set(di, y) + b.oy.k;
    const VI s = hn::Set(di, static_cast<int>(stride));
    const VI c0 = ClampIndex(ix, w), c1 = ClampIndex(ix + hn::Set(di, 1), w);
    const VI r0 = ClampIndex(iy, h) * s, r1 = ClampIndex(iy + hn::Set(di, 1), h) * s;
    b.i00 = r0 + c0;
    b.i01 = r0 + c1;
    b.i10 = r1 + c0;
    b.i11 = r1 + c1;
  }
  return b;
}
HWY_INLINE V SampleBilinear(const float* plane, const Bilinear& b) {
  const D d;
  V a0, b0, a1, b1;
  if (b.loads) {
    a0 = hn::LoadU(d, plane + b.base0);
    b0 = hn::LoadU(d, plane + b.base0 + 1);
    a1 = hn::LoadU(d, plane + b.base1);
    b1 = hn::LoadU(d, plane + b.base1 + 1);
  } else {
    a0 = hn::GatherIndex(d, plane, b.i00);
    b0 = hn::GatherIndex(d, plane, b.i01);
    a1 = hn::GatherIndex(d, plane, b.i10);
    b1 = hn::GatherIndex(d, plane, b.i11);
  }
  const V top = hn::MulAdd(b.ox.f, b0 - a0, a0), bottom = hn::MulAdd(b.ox.f, b1 - a1, a1);
  return hn::MulAdd(b.oy.f, bottom - top, top);
}

void PoissonRows(const PoissonParams& p, const ConstRgbView& in, ConstImageView coc,
                 const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const bool simd =
      SameLayout(in.c[0], coc) && SameLayout(in.c[1], coc) && SameLayout(in.c[2], coc);
  const V one = hn::Set(d, 1.0f);
  const int vec_end = simd ? coc.width / n * n : 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < vec_end; x += n) {
      const V centre = hn::LoadU(d, coc.row(y) + x);
      const V r = CocRadiusQuarterRes(centre);
      V sum0 = hn::Zero(d), sum1 = hn::Zero(d), sum2 = hn::Zero(d), wsum = hn::Zero(d);
      for (int i = 0; i < p.count; ++i) {
        const Bilinear b = PlanBilinear(hn::Set(d, p.px[i]) * r, hn::Set(d, p.py[i]) * r, x, y,
                                        coc.width, coc.height, coc.stride);
        V w = one;
        if (p.depth_aware) {  // mirrors poisson.glsl's poissonSampleWeight
          const V s_coc = SampleBilinear(coc.data, b);
          const V radius = CocRadiusQuarterRes(s_coc);
          const V full = hn::Max(radius, one);
          const V dist = hn::Set(d, p.length[i]) * r;
          const V reach = hn::Min(hn::Max(radius - dist + hn::Set(d, 0.5f), hn::Zero(d)), one);
          // mix(1, full, reach) as GLM computes it: 1 * (1 - reach) + full * reach.
          const V front = hn::MulAdd(full, reach, one - reach);
          w = hn::IfThenElse(hn::Lt(s_coc, centre), front, full);
        }
        sum0 = hn::MulAdd(w, SampleBilinear(in.c[0].data, b), sum0);
        sum1 = hn::MulAdd(w, SampleBilinear(in.c[1].data, b), sum1);
        sum2 = hn::MulAdd(w, SampleBilinear(in.c[2].data, b), sum2);
        wsum = wsum + w;
      }
      hn::StoreU(sum0 / wsum, d, out.c[0].row(y) + x);
      hn::StoreU(sum1 / wsum, d, out.c[1].row(y) + x);
      hn::StoreU(sum2 / wsum, d, out.c[2].row(y) + x);
    }
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = vec_end; x < coc.width; ++x) ref::poisson(p, in, coc, out, x, y);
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
