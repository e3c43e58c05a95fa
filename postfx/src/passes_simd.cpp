// The SIMD path: the same math as passes.h's reference, vectorised across pixels of a row
// with Highway and compiled once per target (dynamic dispatch; see simd_passes()).
//
// The blurs read at per-pixel offsets (the tap offset scaled by each pixel's own CoC), so
// lanes want different addresses. Gathers are slow, but CoC varies smoothly almost
// everywhere, so across one vector the integer part of an offset takes only a few values:
// then a few contiguous loads and selects fetch exactly what a gather would. Only where the
// integer parts spread further (depth edges) or run off the image do we gather. Both ways
// give bit-identical results. Row tails shorter than a vector use the reference per pixel.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "passes_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>

#include <vector>

#include "passes.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;

// Largest spread of integer offsets across a vector still fetched with loads and selects.
constexpr int kMaxSpread = 3;

HWY_INLINE V RadiusQuarterRes(V coc) {
  const D d;
  return hn::Abs(coc) * hn::Set(d, 0.25f);
}

HWY_INLINE VI ClampIndex(VI i, int n) {
  const DI di;
  return hn::Min(hn::Max(i, hn::Zero(di)), hn::Set(di, n - 1));
}

// One tap's per-lane offsets split into integer part k and fraction f, and how far k spreads.
struct Offsets {
  VI k;
  V f;
  int kmin, spread;
};
HWY_INLINE Offsets SplitOffsets(V offset) {
  const D d;
  const DI di;
  const V fl = hn::Floor(offset);
  Offsets o;
  o.f = offset - fl;
  o.k = hn::ConvertTo(di, fl);
  // Smooth CoC makes one integer offset for all lanes the common case: test that first, on
  // the floats, which is cheaper than on the converted integers.
  const float first = hn::GetLane(fl);
  if (hn::AllTrue(d, hn::Eq(fl, hn::Set(d, first)))) {
    o.kmin = static_cast<int>(first);
    o.spread = 0;
  } else {
    o.kmin = hn::GetLane(hn::MinOfLanes(di, o.k));
    o.spread = hn::GetLane(hn::MaxOfLanes(di, o.k)) - o.kmin;
  }
  return o;
}

// Picks, per lane, the sample pair at integer offset k from the loaded runs `load(j)`, j being
// k - kmin, and interpolates. load(j) must return the samples at offset kmin + j for all lanes.
template <class Load>
HWY_INLINE V SelectAndLerp(const Offsets& o, const Load& load) {
  const D d;
  const DI di;
  V cur = load(0), nxt = load(1);
  V a = cur, b = nxt;
  for (int j = 1; j <= o.spread; ++j) {
    cur = nxt;
    nxt = load(j + 1);
    const auto m = hn::RebindMask(d, hn::Eq(o.k, hn::Set(di, o.kmin + j)));
    a = hn::IfThenElse(m, cur, a);
    b = hn::IfThenElse(m, nxt, b);
  }
  return hn::MulAdd(o.f, b - a, a);
}

// Fetching along a row: lane l reads row[x + l + k_l] and the sample after it.
struct RowFetch {
  Offsets o;
  bool loads;
  int start;
  VI i0, i1;  // clamped indices, when gathering
};
HWY_INLINE RowFetch PlanRow(V offset, int x, int width) {
  const D d;
  const DI di;
  const int n = static_cast<int>(hn::Lanes(d));
  RowFetch r;
  r.o = SplitOffsets(offset);
  r.start = x + r.o.kmin;
  r.loads = r.o.spread <= kMaxSpread && r.start >= 0 && r.start + r.o.spread + 1 + n <= width;
  if (!r.loads) {
    const VI i = hn::Iota(di, x) + r.o.k;
    r.i0 = ClampIndex(i, width);
    r.i1 = ClampIndex(i + hn::Set(di, 1), width);
  }
  return r;
}
HWY_INLINE V FetchRow(const float* row, const RowFetch& r) {
  const D d;
  if (HWY_LIKELY(r.loads && r.o.spread == 0)) {
    const V a = hn::LoadU(d, row + r.start), b = hn::LoadU(d, row + r.start + 1);
    return hn::MulAdd(r.o.f, b - a, a);
  }
  if (!r.loads) {
    const V a = hn::GatherIndex(d, row, r.i0), b = hn::GatherIndex(d, row, r.i1);
    return hn::MulAdd(r.o.f, b - a, a);
  }
  const float* p = row + r.start;
  return SelectAndLerp(r.o, [&](int j) { return hn::LoadU(d, p + j); });
}

// Fetching along a column: lane l reads plane(x + l, y + k_l) and the row after it.
struct ColFetch {
  Offsets o;
  bool loads;
  std::ptrdiff_t rows[kMaxSpread + 2];  // flat index of (x, clamped y + kmin + j), when loading
  VI i0, i1;                            // clamped flat indices, when gathering
};
HWY_INLINE ColFetch PlanCol(V offset, int x, int y, int height, std::ptrdiff_t stride) {
  const DI di;
  ColFetch c;
  c.o = SplitOffsets(offset);
  c.loads = c.o.spread <= kMaxSpread;
  if (c.loads) {
    for (int j = 0; j <= c.o.spread + 1; ++j)
      c.rows[j] = std::clamp(y + c.o.kmin + j, 0, height - 1) * stride + x;
  } else {
    const VI r = hn::Set(di, y) + c.o.k;
    const VI s = hn::Set(di, static_cast<int>(stride)), col = hn::Iota(di, x);
    c.i0 = ClampIndex(r, height) * s + col;
    c.i1 = ClampIndex(r + hn::Set(di, 1), height) * s + col;
  }
  return c;
}
HWY_INLINE V FetchCol(const float* plane, const ColFetch& c) {
  const D d;
  if (HWY_LIKELY(c.loads && c.o.spread == 0)) {
    const V a = hn::LoadU(d, plane + c.rows[0]), b = hn::LoadU(d, plane + c.rows[1]);
    return hn::MulAdd(c.o.f, b - a, a);
  }
  if (!c.loads) {
    const V a = hn::GatherIndex(d, plane, c.i0), b = hn::GatherIndex(d, plane, c.i1);
    return hn::MulAdd(c.o.f, b - a, a);
  }
  return SelectAndLerp(c.o, [&](int j) { return hn::LoadU(d, plane + c.rows[j]); });
}

void CocRows(const CocParams& p, ConstImageView depth, ImageView coc, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V one = hn::Set(d, 1.0f), focus = hn::Set(d, p.focus_m), maxc = hn::Set(d, p.max_coc_px);
  for (int y = y0; y < y1; ++y) {
    const float* in = depth.row(y);
    float* out = coc.row(y);
    int x = 0;
    for (; x + n <= coc.width; x += n) {
      const V z = hn::LoadU(d, in + x);
      V c;
      if (p.model == CocModelKind::ThinLens) {
        c = hn::Set(d, p.scale_px) * (one - focus / z);
        c = hn::Min(hn::Max(c, hn::Neg(maxc)), maxc);
      } else {
        const V blur = hn::Min(hn::Abs(z - focus) / hn::Set(d, p.focal_range_m), one);
        c = hn::IfThenElse(hn::Lt(z, focus), hn::Neg(blur), blur) * maxc;
      }
      hn::StoreU(c, d, out + x);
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
      auto box = [&](ConstImageView v) {
        const float* ra = v.row(ya) + 2 * x;
        const float* rb = v.row(yb) + 2 * x;
        const V a0 = hn::LoadU(d, ra), a1 = hn::LoadU(d, ra + n);
        const V b0 = hn::LoadU(d, rb), b1 = hn::LoadU(d, rb + n);
        const V top = hn::ConcatEven(d, a1, a0) + hn::ConcatOdd(d, a1, a0);
        const V bottom = hn::ConcatEven(d, b1, b0) + hn::ConcatOdd(d, b1, b0);
        return (top + bottom) * quarter;
      };
      for (int ch = 0; ch < 3; ++ch) hn::StoreU(box(color.c[ch]), d, half.c[ch].row(y) + x);
      hn::StoreU(box(coc), d, half_coc.row(y) + x);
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

bool SameLayout(ConstImageView a, ConstImageView b) {
  return a.width == b.width && a.height == b.height && a.stride == b.stride;
}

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
      const V r = RadiusQuarterRes(centre);
      V sum0 = hn::Zero(d), sum1 = hn::Zero(d), sum2 = hn::Zero(d), wsum = hn::Zero(d);
      for (int i = 0; i < p.count; ++i) {
        const Bilinear b = PlanBilinear(hn::Set(d, p.px[i]) * r, hn::Set(d, p.py[i]) * r, x, y,
                                        coc.width, coc.height, coc.stride);
        V w = one;
        if (p.depth_aware) {
          const V s_coc = SampleBilinear(coc.data, b);
          const V radius = RadiusQuarterRes(s_coc);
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

// How the 1-D passes fetch one tap for one vector, shared by every plane the tap reads. The
// fast case (all lanes share the integer offset and stay inside the image) keeps two flat
// indices; any other keeps the offsets and re-plans in full (PlanRow / PlanCol).
struct TapPlan {
  V f, offset;
  std::ptrdiff_t a, b;
  bool fast;
};

HWY_INLINE TapPlan PlanRowTap(V offset, int x, int width) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const Offsets o = SplitOffsets(offset);
  TapPlan t;
  t.f = o.f;
  t.offset = offset;
  t.a = x + o.kmin;
  t.b = t.a + 1;
  t.fast = o.spread == 0 && t.a >= 0 && t.a + 1 + n <= width;
  return t;
}
HWY_INLINE V FetchRowTap(const float* row, const TapPlan& t, int x, int width) {
  const D d;
  if (HWY_LIKELY(t.fast)) {
    const V a = hn::LoadU(d, row + t.a), b = hn::LoadU(d, row + t.b);
    return hn::MulAdd(t.f, b - a, a);
  }
  return FetchRow(row, PlanRow(t.offset, x, width));
}

HWY_INLINE TapPlan PlanColTap(V offset, int x, int y, int height, std::ptrdiff_t stride) {
  const Offsets o = SplitOffsets(offset);
  TapPlan t;
  t.f = o.f;
  t.offset = offset;
  t.a = std::clamp(y + o.kmin, 0, height - 1) * stride + x;
  t.b = std::clamp(y + o.kmin + 1, 0, height - 1) * stride + x;
  t.fast = o.spread == 0;
  return t;
}
// Accumulators as nested structs rather than arrays, which the compiler keeps in registers:
// one per component, part (real, imaginary) and channel, so the FMA chains stay short.
template <int C>
struct Acc {
  V re0, re1, re2, im0, im1, im2;
  Acc<C - 1> rest;
};
template <>
struct Acc<0> {};

template <int C>
HWY_INLINE void ZeroAcc(Acc<C>& acc) {
  if constexpr (C > 0) {
    const D d;
    acc.re0 = acc.re1 = acc.re2 = acc.im0 = acc.im1 = acc.im2 = hn::Zero(d);
    ZeroAcc(acc.rest);
  }
}

// Weights broadcast once per call into whole vectors, so FMAs take them straight from memory.
class WeightTable {
 public:
  WeightTable(int taps, int columns) : columns_(columns) {
    const D d;
    lanes_ = hn::Lanes(d);
    data_ = hwy::AllocateAligned<float>(static_cast<std::size_t>(taps) * columns * lanes_);
  }
  void set(int tap, int column, float w) {
    const D d;
    hn::Store(hn::Set(d, w), d, ptr(tap, column));
  }
  V get(int tap, int column) const {
    const D d;
    return hn::Load(d, ptr(tap, column));
  }

 private:
  float* ptr(int tap, int column) const {
    return data_.get() + (static_cast<std::size_t>(tap) * columns_ + column) * lanes_;
  }
  hwy::AlignedFreeUniquePtr<float[]> data_;
  int columns_;
  std::size_t lanes_;
};

// x pass: the three channels' samples of tap i feed every component's two weights.
template <int C, int K = 0>
HWY_INLINE void AccumulateX(Acc<C>& acc, const WeightTable& w, int i, V s0, V s1, V s2) {
  if constexpr (C > 0) {
    const V wr = w.get(i, 2 * K), wi = w.get(i, 2 * K + 1);
    acc.re0 = hn::MulAdd(wr, s0, acc.re0);
    acc.re1 = hn::MulAdd(wr, s1, acc.re1);
    acc.re2 = hn::MulAdd(wr, s2, acc.re2);
    acc.im0 = hn::MulAdd(wi, s0, acc.im0);
    acc.im1 = hn::MulAdd(wi, s1, acc.im1);
    acc.im2 = hn::MulAdd(wi, s2, acc.im2);
    AccumulateX<C - 1, K + 1>(acc.rest, w, i, s0, s1, s2);
  }
}
// Stores one block: per component re R, re G, re B, im R, im G, im B, one vector each.
template <int C, int K = 0>
HWY_INLINE void StoreX(const Acc<C>& acc, float* block) {
  if constexpr (C > 0) {
    const D d;
    const std::size_t n = hn::Lanes(d);
    float* b = block + 6 * K * n;
    hn::Store(acc.re0, d, b);
    hn::Store(acc.re1, d, b + n);
    hn::Store(acc.re2, d, b + 2 * n);
    hn::Store(acc.im0, d, b + 3 * n);
    hn::Store(acc.im1, d, b + 4 * n);
    hn::Store(acc.im2, d, b + 5 * n);
    StoreX<C - 1, K + 1>(acc.rest, block);
  }
}

// y pass (Niemitalo's form), one component at a time over the tap plans: two real weights
// on the x pass's real and imaginary values of each channel, six accumulators. In the fast
// case the interpolation moves into the weights, w (a + f (b - a)) = (w - w f) a + (w f) b,
// computed once per tap for all three channels.
struct YAcc {
  V re0, re1, re2, im0, im1, im2;
};
HWY_INLINE void AccumulateYFast(YAcc& acc, V wr, V wi, const float* const* pl, V f,
                                std::ptrdiff_t a, std::ptrdiff_t b) {
  const D d;
  const V wrb = wr * f, wib = wi * f;
  const V wra = wr - wrb, wia = wi - wib;
  acc.re0 =
      hn::MulAdd(wrb, hn::LoadU(d, pl[0] + b), hn::MulAdd(wra, hn::LoadU(d, pl[0] + a), acc.re0));
  acc.re1 =
      hn::MulAdd(wrb, hn::LoadU(d, pl[1] + b), hn::MulAdd(wra, hn::LoadU(d, pl[1] + a), acc.re1));
  acc.re2 =
      hn::MulAdd(wrb, hn::LoadU(d, pl[2] + b), hn::MulAdd(wra, hn::LoadU(d, pl[2] + a), acc.re2));
  acc.im0 =
      hn::MulAdd(wib, hn::LoadU(d, pl[3] + b), hn::MulAdd(wia, hn::LoadU(d, pl[3] + a), acc.im0));
  acc.im1 =
      hn::MulAdd(wib, hn::LoadU(d, pl[4] + b), hn::MulAdd(wia, hn::LoadU(d, pl[4] + a), acc.im1));
  acc.im2 =
      hn::MulAdd(wib, hn::LoadU(d, pl[5] + b), hn::MulAdd(wia, hn::LoadU(d, pl[5] + a), acc.im2));
}
HWY_INLINE void AccumulateYGeneral(YAcc& acc, V wr, V wi, const float* const* pl,
                                   const ColFetch& f) {
  acc.re0 = hn::MulAdd(wr, FetchCol(pl[0], f), acc.re0);
  acc.re1 = hn::MulAdd(wr, FetchCol(pl[1], f), acc.re1);
  acc.re2 = hn::MulAdd(wr, FetchCol(pl[2], f), acc.re2);
  acc.im0 = hn::MulAdd(wi, FetchCol(pl[3], f), acc.im0);
  acc.im1 = hn::MulAdd(wi, FetchCol(pl[4], f), acc.im1);
  acc.im2 = hn::MulAdd(wi, FetchCol(pl[5], f), acc.im2);
}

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
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      Rgb acc[2] = {ZeroRgb(), ZeroRgb()};
      for (int i = 0; i < p.taps; ++i) {
        Rgb& a = acc[i & 1];
        const V wt = hn::Set(d, p.weights[i]);
        const TapPlan t = PlanRowTap(hn::Set(d, p.offsets[i]) * r, x, w);
        if (HWY_LIKELY(t.fast)) {
          AccumulateSplit(a, wt, t.f, r0, r1, r2, t.a, t.b);
        } else {
          const RowFetch f = PlanRow(t.offset, x, w);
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
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      Rgb acc[2] = {ZeroRgb(), ZeroRgb()};
      for (int i = 0; i < p.taps; ++i) {
        Rgb& a = acc[i & 1];
        const V wt = hn::Set(d, p.weights[i]);
        const TapPlan t = PlanColTap(hn::Set(d, p.offsets[i]) * r, x, y, h, stride);
        if (HWY_LIKELY(t.fast)) {
          AccumulateSplit(a, wt, t.f, p0, p1, p2, t.a, t.b);
        } else {
          const ColFetch f = PlanCol(t.offset, x, y, h, stride);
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

// The circular passes run whole vectors up to the padded width: their buffers are ours and
// their rows padded (Plane), and lanes past the width read clamped samples.
bool PaddedForVectors(ConstImageView v) {
  const D d;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(hn::Lanes(d));
  return (v.width + n - 1) / n * n <= v.stride;
}

template <int C>
void CircXRowsT(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
                const CircularTemp& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  HWY_ASSERT(PaddedForVectors(coc) && out.blocked.width >= 6 * C * coc.stride);
  WeightTable w(p.taps, 2 * C);
  for (int i = 0; i < p.taps; ++i)
    for (int c = 0; c < C; ++c) {
      w.set(i, 2 * c, p.x_re[c][i]);
      w.set(i, 2 * c + 1, p.x_im[c][i]);
    }
  for (int y = y0; y < y1; ++y) {
    const float* r0 = in.c[0].row(y);
    const float* r1 = in.c[1].row(y);
    const float* r2 = in.c[2].row(y);
    for (int x = 0; x < coc.width; x += n) {
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      Acc<C> acc;
      ZeroAcc(acc);
      for (int i = 0; i < p.taps; ++i) {
        const TapPlan t = PlanRowTap(hn::Set(d, p.offsets[i]) * r, x, coc.width);
        AccumulateX(acc, w, i, FetchRowTap(r0, t, x, coc.width), FetchRowTap(r1, t, x, coc.width),
                    FetchRowTap(r2, t, x, coc.width));
      }
      StoreX(acc, out.blocked.row(y) + 6 * C * x);
    }
  }
}

template <int C>
void CircYRowsT(const CircularParams& p, const CircularTemp& in, ConstImageView coc,
                const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  HWY_ASSERT(PaddedForVectors(coc) && PaddedForVectors(out.c[0]) && PaddedForVectors(out.c[1]) &&
             PaddedForVectors(out.c[2]));
  const std::ptrdiff_t stride = in.blocked.stride;
  const int h = coc.height;
  WeightTable w(p.taps, 2 * C);
  for (int i = 0; i < p.taps; ++i)
    for (int c = 0; c < C; ++c) {
      w.set(i, 2 * c, p.y_re[c][i]);
      w.set(i, 2 * c + 1, p.y_im[c][i]);
    }
  // Tap plans of the current vector, kept as separate arrays and written field by field:
  // building a TapPlan and copying it stalls on store forwarding.
  const auto plan_f = hwy::AllocateAligned<float>(static_cast<std::size_t>(p.taps) * n);
  const auto plan_offset = hwy::AllocateAligned<float>(static_cast<std::size_t>(p.taps) * n);
  std::ptrdiff_t plan_a[kMaxTaps], plan_b[kMaxTaps];
  bool plan_fast[kMaxTaps];
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < coc.width; x += n) {
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      const int block = 6 * C * x;  // the block's first float within a row
      for (int i = 0; i < p.taps; ++i) {
        const V offset = hn::Set(d, p.offsets[i]) * r;
        const Offsets o = SplitOffsets(offset);
        hn::Store(o.f, d, plan_f.get() + i * n);
        hn::Store(offset, d, plan_offset.get() + i * n);
        plan_a[i] = std::clamp(y + o.kmin, 0, h - 1) * stride + block;
        plan_b[i] = std::clamp(y + o.kmin + 1, 0, h - 1) * stride + block;
        plan_fast[i] = o.spread == 0;
      }
      V o0 = hn::Zero(d), o1 = hn::Zero(d), o2 = hn::Zero(d);
      for (int c = 0; c < C; ++c) {
        // Within a block, component c holds re R, re G, re B, im R, im G, im B.
        const float* pl[6];
        for (int k = 0; k < 6; ++k) pl[k] = in.blocked.data + (6 * c + k) * n;
        YAcc acc;
        acc.re0 = acc.re1 = acc.re2 = acc.im0 = acc.im1 = acc.im2 = hn::Zero(d);
        for (int i = 0; i < p.taps; ++i) {
          const V wr = w.get(i, 2 * c), wi = w.get(i, 2 * c + 1);
          if (HWY_LIKELY(plan_fast[i])) {
            AccumulateYFast(acc, wr, wi, pl, hn::Load(d, plan_f.get() + i * n), plan_a[i],
                            plan_b[i]);
          } else {
            const ColFetch f = PlanCol(hn::Load(d, plan_offset.get() + i * n), block, y, h, stride);
            AccumulateYGeneral(acc, wr, wi, pl, f);
          }
        }
        o0 = o0 + (acc.re0 + acc.im0);
        o1 = o1 + (acc.re1 + acc.im1);
        o2 = o2 + (acc.re2 + acc.im2);
      }
      hn::StoreU(hn::Max(o0, hn::Zero(d)), d, out.c[0].row(y) + x);
      hn::StoreU(hn::Max(o1, hn::Zero(d)), d, out.c[1].row(y) + x);
      hn::StoreU(hn::Max(o2, hn::Zero(d)), d, out.c[2].row(y) + x);
    }
  }
}

void CircXRows(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
               const CircularTemp& out, int y0, int y1) {
  switch (p.components) {
    case 1: return CircXRowsT<1>(p, in, coc, out, y0, y1);
    case 2: return CircXRowsT<2>(p, in, coc, out, y0, y1);
    case 3: return CircXRowsT<3>(p, in, coc, out, y0, y1);
    case 4: return CircXRowsT<4>(p, in, coc, out, y0, y1);
    case 5: return CircXRowsT<5>(p, in, coc, out, y0, y1);
    default: return CircXRowsT<6>(p, in, coc, out, y0, y1);
  }
}

void CircYRows(const CircularParams& p, const CircularTemp& in, ConstImageView coc,
               const RgbView& out, int y0, int y1) {
  switch (p.components) {
    case 1: return CircYRowsT<1>(p, in, coc, out, y0, y1);
    case 2: return CircYRowsT<2>(p, in, coc, out, y0, y1);
    case 3: return CircYRowsT<3>(p, in, coc, out, y0, y1);
    case 4: return CircYRowsT<4>(p, in, coc, out, y0, y1);
    case 5: return CircYRowsT<5>(p, in, coc, out, y0, y1);
    default: return CircYRowsT<6>(p, in, coc, out, y0, y1);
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
    hn::StoreU(hn::MulAdd(f, b - t, t), d, padded.data() + 1 + i);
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
    const V even = hn::MulAdd(three_quarters, c - l, l), odd = hn::MulAdd(quarter, r - c, c);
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
  const V one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f);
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
      const V a =
          hn::Min(hn::Max((hn::Abs(hn::LoadU(d, coc.row(y) + x)) - one) * half, hn::Zero(d)), one);
      const V keep = one - a;
      for (int ch = 0; ch < 3; ++ch) {
        const V sharp = hn::LoadU(d, color.c[ch].row(y) + x);
        hn::StoreU(hn::MulAdd(hn::LoadU(d, up[ch].data() + x), a, sharp * keep), d,
                   out.c[ch].row(y) + x);
      }
    }
    for (; x < coc.width; ++x)
      for (int ch = 0; ch < 3; ++ch)
        out.c[ch].at(x, y) =
            glsl::mix(color.c[ch].at(x, y), up[ch][x], glsl::dofBlendFactor(coc.at(x, y)));
  }
}

const PassKernels kTable{CocRows,   DownsampleRows, PoissonRows,   GaussXRows, GaussYRows,
                         CircXRows, CircYRows,      CompositeRows, true};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace postfx {

const PassKernels* simd_passes(std::int64_t target) {
#if HWY_TARGETS & HWY_SCALAR
  if (target == HWY_SCALAR) return &N_SCALAR::kTable;
#endif
#if HWY_TARGETS & HWY_SSE4
  if (target == HWY_SSE4) return &N_SSE4::kTable;
#endif
#if HWY_TARGETS & HWY_AVX2
  if (target == HWY_AVX2) return &N_AVX2::kTable;
#endif
#if HWY_TARGETS & HWY_AVX3
  if (target == HWY_AVX3) return &N_AVX3::kTable;
#endif
  (void)target;
  return nullptr;
}

std::int64_t simd_supported_targets() {
  return hwy::SupportedTargets();
}

}  // namespace postfx
#endif  // HWY_ONCE
