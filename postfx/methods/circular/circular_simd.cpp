// The circular kernel's two passes as Highway SIMD: the same math as circular_x.glsl and
// circular_y.glsl through circular.h's reference, vectorised across a row's pixels.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "methods/circular/circular_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>

#include "methods/circular/circular.h"

#include "simd/fetch-inl.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {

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

// x pass: the three channels' samples of tap i feed every component's two weights, component
// K's into the first six accumulators, the later components' into rest.
template <int K = 0, class... Rest>
HWY_INLINE void AccumulateX(const WeightTable& w, int i, V s0, V s1, V s2, V& re0, V& re1, V& re2,
                            V& im0, V& im1, V& im2, Rest&... rest) {
  const V wr = w.get(i, 2 * K), wi = w.get(i, 2 * K + 1);
  re0 = hn::MulAdd(wr, s0, re0);
  re1 = hn::MulAdd(wr, s1, re1);
  re2 = hn::MulAdd(wr, s2, re2);
  im0 = hn::MulAdd(wi, s0, im0);
  im1 = hn::MulAdd(wi, s1, im1);
  im2 = hn::MulAdd(wi, s2, im2);
  if constexpr (sizeof...(Rest) > 0) AccumulateX<K + 1>(w, i, s0, s1, s2, rest...);
}
// Stores one block: per component re R, re G, re B, im R, im G, im B, one vector each.
template <int K = 0, class... Rest>
HWY_INLINE void StoreX(float* block, V re0, V re1, V re2, V im0, V im1, V im2,
                       const Rest&... rest) {
  const D d;
  const std::size_t n = hn::Lanes(d);
  float* b = block + 6 * K * n;
  hn::Store(re0, d, b);
  hn::Store(re1, d, b + n);
  hn::Store(re2, d, b + 2 * n);
  hn::Store(im0, d, b + 3 * n);
  hn::Store(im1, d, b + 4 * n);
  hn::Store(im2, d, b + 5 * n);
  if constexpr (sizeof...(Rest) > 0) StoreX<K + 1>(block, rest...);
}

// One vector of the x pass (radius r at pixels x..), into its block. The accumulators, one per
// component, part (real, imaginary) and channel so that the FMA chains stay short, are locals,
// which the compiler keeps in registers (SVE allows no struct or array of vectors): each level
// of the recursion declares one component's six, zeroed, and the last runs the taps with all
// 6 C of them.
template <int C, class... Acc>
HWY_INLINE void CircXVector(const CircularParams& p, const WeightTable& w, const float* r0,
                            const float* r1, const float* r2, V r, int x, int width, float* block,
                            Acc&... acc) {
  const D d;
  if constexpr (sizeof...(Acc) < 6 * C) {
    V re0 = hn::Zero(d), re1 = re0, re2 = re0, im0 = re0, im1 = re0, im2 = re0;
    CircXVector<C>(p, w, r0, r1, r2, r, x, width, block, acc..., re0, re1, re2, im0, im1, im2);
  } else {
    for (int i = 0; i < p.taps; ++i) {
      VI k;
      V f;
      const RowFetch t = PlanRow(hn::Mul(hn::Set(d, p.offsets[i]), r), x, width, k, f);
      AccumulateX(w, i, FetchRow(r0, t, k, f), FetchRow(r1, t, k, f), FetchRow(r2, t, k, f),
                  acc...);
    }
    StoreX(block, acc...);
  }
}

// y pass (Niemitalo's form), one component at a time over the tap plans: two real weights
// on the x pass's real and imaginary values of each channel, six accumulators. In the fast
// case the interpolation moves into the weights, w (a + f (b - a)) = (w - w f) a + (w f) b,
// computed once per tap for all three channels.
HWY_INLINE void AccumulateYFast(V& re0, V& re1, V& re2, V& im0, V& im1, V& im2, V wr, V wi,
                                const float* const* pl, V f, std::ptrdiff_t a, std::ptrdiff_t b) {
  const D d;
  const V wrb = hn::Mul(wr, f), wib = hn::Mul(wi, f);
  const V wra = hn::Sub(wr, wrb), wia = hn::Sub(wi, wib);
  re0 = hn::MulAdd(wrb, hn::LoadU(d, pl[0] + b), hn::MulAdd(wra, hn::LoadU(d, pl[0] + a), re0));
  re1 = hn::MulAdd(wrb, hn::LoadU(d, pl[1] + b), hn::MulAdd(wra, hn::LoadU(d, pl[1] + a), re1));
  re2 = hn::MulAdd(wrb, hn::LoadU(d, pl[2] + b), hn::MulAdd(wra, hn::LoadU(d, pl[2] + a), re2));
  im0 = hn::MulAdd(wib, hn::LoadU(d, pl[3] + b), hn::MulAdd(wia, hn::LoadU(d, pl[3] + a), im0));
  im1 = hn::MulAdd(wib, hn::LoadU(d, pl[4] + b), hn::MulAdd(wia, hn::LoadU(d, pl[4] + a), im1));
  im2 = hn::MulAdd(wib, hn::LoadU(d, pl[5] + b), hn::MulAdd(wia, hn::LoadU(d, pl[5] + a), im2));
}
HWY_INLINE void AccumulateYGeneral(V& re0, V& re1, V& re2, V& im0, V& im1, V& im2, V wr, V wi,
                                   const float* const* pl, const ColFetch& c, VI k, V f) {
  re0 = hn::MulAdd(wr, FetchCol(pl[0], c, k, f), re0);
  re1 = hn::MulAdd(wr, FetchCol(pl[1], c, k, f), re1);
  re2 = hn::MulAdd(wr, FetchCol(pl[2], c, k, f), re2);
  im0 = hn::MulAdd(wi, FetchCol(pl[3], c, k, f), im0);
  im1 = hn::MulAdd(wi, FetchCol(pl[4], c, k, f), im1);
  im2 = hn::MulAdd(wi, FetchCol(pl[5], c, k, f), im2);
}

// The circular passes run whole vectors up to the padded width: their buffers are ours and
// their rows padded (Plane), and lanes past the width read clamped samples.
bool PaddedForVectors(ConstImageView v) {
  const D d;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(hn::Lanes(d));
  return (v.width + n - 1) / n * n <= v.stride;
}

template <int C>
void CircXRowsT(const CircularParams& p, const HalfRows& half, const CircularTemp& out,
                const RowRing& ring, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const ConstImageView coc = half.coc;
  HWY_ASSERT(PaddedForVectors(coc) && out.blocked.width >= 6 * C * coc.stride);
  WeightTable w(p.taps, 2 * C);
  for (int i = 0; i < p.taps; ++i)
    for (int c = 0; c < C; ++c) {
      w.set(i, 2 * c, p.x_re[c][i]);
      w.set(i, 2 * c + 1, p.x_im[c][i]);
    }
  for (int y = y0; y < y1; ++y) {
    const int in_y = half.slot(y);
    const float* r0 = half.color.c[0].row(in_y);
    const float* r1 = half.color.c[1].row(in_y);
    const float* r2 = half.color.c[2].row(in_y);
    for (int x = 0; x < coc.width; x += n) {
      const V r = CocRadiusQuarterRes(hn::LoadU(d, coc.row(in_y) + x));
      CircXVector<C>(p, w, r0, r1, r2, r, x, coc.width, out.blocked.row(ring.slot(y)) + 6 * C * x);
    }
  }
}

template <int C>
void CircYRowsT(const CircularParams& p, const CircularTemp& in, const RowRing& ring,
                const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const ConstImageView coc = half.coc;
  HWY_ASSERT(PaddedForVectors(coc) && PaddedForVectors(out.c[0]) && PaddedForVectors(out.c[1]) &&
             PaddedForVectors(out.c[2]));
  const std::ptrdiff_t stride = in.blocked.stride;
  const int h = half.height;
  WeightTable w(p.taps, 2 * C);
  for (int i = 0; i < p.taps; ++i)
    for (int c = 0; c < C; ++c) {
      w.set(i, 2 * c, p.y_re[c][i]);
      w.set(i, 2 * c + 1, p.y_im[c][i]);
    }
  // Tap plans of the current vector, kept as separate arrays and written field by field:
  // building a ColFetch per tap and copying it stalls on store forwarding.
  const auto plan_f = hwy::AllocateAligned<float>(static_cast<std::size_t>(p.taps) * n);
  const auto plan_offset = hwy::AllocateAligned<float>(static_cast<std::size_t>(p.taps) * n);
  std::ptrdiff_t plan_a[kMaxTaps], plan_b[kMaxTaps];
  bool plan_fast[kMaxTaps];
  const RowOffsets row_at(ring, h, stride);
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < coc.width; x += n) {
      const V r = CocRadiusQuarterRes(hn::LoadU(d, coc.row(half.slot(y)) + x));
      const int block = 6 * C * x;  // the block's first float within a row
      for (int i = 0; i < p.taps; ++i) {
        const V offset = hn::Mul(hn::Set(d, p.offsets[i]), r);
        VI k;
        V f;
        const Spread o = SplitOffsets(offset, k, f);
        hn::Store(f, d, plan_f.get() + i * n);
        hn::Store(offset, d, plan_offset.get() + i * n);
        plan_a[i] = row_at(y + o.kmin) + block;
        plan_b[i] = row_at(y + o.kmin + 1) + block;
        plan_fast[i] = o.spread == 0;
      }
      V o0 = hn::Zero(d), o1 = hn::Zero(d), o2 = hn::Zero(d);
      for (int c = 0; c < C; ++c) {
        // Within a block, component c holds re R, re G, re B, im R, im G, im B.
        const float* pl[6];
        for (int k = 0; k < 6; ++k) pl[k] = in.blocked.data + (6 * c + k) * n;
        V re0 = hn::Zero(d), re1 = re0, re2 = re0, im0 = re0, im1 = re0, im2 = re0;
        for (int i = 0; i < p.taps; ++i) {
          const V wr = w.get(i, 2 * c), wi = w.get(i, 2 * c + 1);
          if (HWY_LIKELY(plan_fast[i])) {
            AccumulateYFast(re0, re1, re2, im0, im1, im2, wr, wi, pl,
                            hn::Load(d, plan_f.get() + i * n), plan_a[i], plan_b[i]);
          } else {
            VI k;
            V f;
            const ColFetch plan = PlanCol(hn::Load(d, plan_offset.get() + i * n), block, y, h,
                                          stride, ring, row_at, k, f);
            AccumulateYGeneral(re0, re1, re2, im0, im1, im2, wr, wi, pl, plan, k, f);
          }
        }
        o0 = hn::Add(o0, hn::Add(re0, im0));
        o1 = hn::Add(o1, hn::Add(re1, im1));
        o2 = hn::Add(o2, hn::Add(re2, im2));
      }
      hn::StoreU(hn::Max(o0, hn::Zero(d)), d, out.c[0].row(y - out_row0) + x);
      hn::StoreU(hn::Max(o1, hn::Zero(d)), d, out.c[1].row(y - out_row0) + x);
      hn::StoreU(hn::Max(o2, hn::Zero(d)), d, out.c[2].row(y - out_row0) + x);
    }
  }
}

void CircXRows(const CircularParams& p, const HalfRows& half, const CircularTemp& out,
               const RowRing& ring, int y0, int y1) {
  switch (p.components) {
    case 1: return CircXRowsT<1>(p, half, out, ring, y0, y1);
    case 2: return CircXRowsT<2>(p, half, out, ring, y0, y1);
    case 3: return CircXRowsT<3>(p, half, out, ring, y0, y1);
    case 4: return CircXRowsT<4>(p, half, out, ring, y0, y1);
    case 5: return CircXRowsT<5>(p, half, out, ring, y0, y1);
    default: return CircXRowsT<6>(p, half, out, ring, y0, y1);
  }
}

void CircYRows(const CircularParams& p, const CircularTemp& in, const RowRing& ring,
               const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1) {
  switch (p.components) {
    case 1: return CircYRowsT<1>(p, in, ring, half, out, out_row0, y0, y1);
    case 2: return CircYRowsT<2>(p, in, ring, half, out, out_row0, y0, y1);
    case 3: return CircYRowsT<3>(p, in, ring, half, out, out_row0, y0, y1);
    case 4: return CircYRowsT<4>(p, in, ring, half, out, out_row0, y0, y1);
    case 5: return CircYRowsT<5>(p, in, ring, half, out, out_row0, y0, y1);
    default: return CircYRowsT<6>(p, in, ring, half, out, out_row0, y0, y1);
  }
}

const CircularKernels kCircularTable{CircXRows, CircYRows};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "simd/targets.h"
namespace postfx {

const CircularKernels* circular_simd_kernels(std::int64_t target) {
  return pick_simd_table<CircularKernels>(target, POSTFX_SIMD_TABLES(kCircularTable));
}

}  // namespace postfx
#endif  // HWY_ONCE
