// Shared by every SIMD pass (included once per Highway target): fetching a row's samples at
// per-lane offsets. The blurs read at per-pixel offsets (the tap offset scaled by each pixel's
// own CoC), so lanes want different addresses. Gathers are slow, but CoC varies smoothly almost
// everywhere, so across one vector the integer part of an offset takes only a few values: then
// a few contiguous loads and selects fetch exactly what a gather would. Only where the integer
// parts spread further (depth edges) or run off the image do we gather. Both ways give
// bit-identical results. The plans below hold scalars only; a tap's vectors (its integer
// offsets k and fractions f) stay with the caller, since no struct may hold an SVE vector.
#if defined(POSTFX_SIMD_FETCH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef POSTFX_SIMD_FETCH_INL_H_
#undef POSTFX_SIMD_FETCH_INL_H_
#else
#define POSTFX_SIMD_FETCH_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>

#include "postfx/image.h"
#include "rolling_band.h"
#include "simd/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {

// Largest spread of integer offsets across a vector still fetched with loads and selects.
constexpr int kMaxSpread = 3;

HWY_INLINE VI ClampIndex(VI i, int n) {
  const DI di;
  return hn::Min(hn::Max(i, hn::Zero(di)), hn::Set(di, n - 1));
}

// How far one tap's per-lane integer offsets k spread: their least value and max - min.
struct Spread {
  int kmin, spread;
};
// Splits one tap's per-lane offsets into integer part k and fraction f.
HWY_INLINE Spread SplitOffsets(V offset, VI& k, V& f) {
  const D d;
  const DI di;
  const V fl = hn::Floor(offset);
  f = hn::Sub(offset, fl);
  k = hn::ConvertTo(di, fl);
  // Smooth CoC makes one integer offset for all lanes the common case: test that first, on
  // the floats, which is cheaper than on the converted integers.
  const float first = hn::GetLane(fl);
  if (hn::AllTrue(d, hn::Eq(fl, hn::Set(d, first)))) return {static_cast<int>(first), 0};
  const int kmin = hn::GetLane(hn::MinOfLanes(di, k));
  return {kmin, hn::GetLane(hn::MaxOfLanes(di, k)) - kmin};
}

// Picks, per lane, the sample pair at integer offset k from the loaded runs `load(j)`, j being
// k - kmin, and interpolates by f. load(j) must return the samples at offset kmin + j for all
// lanes.
template <class Load>
HWY_INLINE V SelectAndLerp(const Spread& o, VI k, V f, const Load& load) {
  const D d;
  const DI di;
  V cur = load(0), nxt = load(1);
  V a = cur, b = nxt;
  for (int j = 1; j <= o.spread; ++j) {
    cur = nxt;
    nxt = load(j + 1);
    const auto m = hn::RebindMask(d, hn::Eq(k, hn::Set(di, o.kmin + j)));
    a = hn::IfThenElse(m, cur, a);
    b = hn::IfThenElse(m, nxt, b);
  }
  return hn::MulAdd(f, hn::Sub(b, a), a);
}

// One tap's fetch plan along a row or a column, shared by every plane the tap reads. Planning
// is cheap: the offsets, and where loads can serve, where they start. `fast` is the common case
// (every lane the same integer offset, inside the image): two plain loads, whose flat indices
// a and b a pass may use directly (the Gaussian folds the interpolation into its weights).
// Otherwise the fetch selects among a few loads, or gathers, working its clamped indices out
// only then, per plane: that path is rare, and keeping the plan small keeps it in registers.
// Planning fills in the tap's k and f, which every fetch of the plan takes with it.
struct RowFetch {  // lane l reads row[x + l + k_l] and the sample after it
  Spread o;
  bool loads, fast;
  std::ptrdiff_t a, b;  // flat indices of the two loads (a = x + kmin), when loading
  int x, width;
};
HWY_INLINE RowFetch PlanRow(V offset, int x, int width, VI& k, V& f) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  RowFetch r;
  r.o = SplitOffsets(offset, k, f);
  r.a = x + r.o.kmin;
  r.b = r.a + 1;
  r.loads = r.o.spread <= kMaxSpread && r.a >= 0 && r.a + r.o.spread + 1 + n <= width;
  r.fast = r.loads && r.o.spread == 0;
  r.x = x;
  r.width = width;
  return r;
}
HWY_INLINE V FetchRow(const float* row, const RowFetch& r, VI k, V f) {
  const D d;
  if (HWY_LIKELY(r.fast)) {
    const V a = hn::LoadU(d, row + r.a), b = hn::LoadU(d, row + r.b);
    return hn::MulAdd(f, hn::Sub(b, a), a);
  }
  if (!r.loads) {
    const DI di;
    const VI i = hn::Add(hn::Iota(di, r.x), k);
    const V a = hn::GatherIndex(d, row, ClampIndex(i, r.width));
    const V b = hn::GatherIndex(d, row, ClampIndex(hn::Add(i, hn::Set(di, 1)), r.width));
    return hn::MulAdd(f, hn::Sub(b, a), a);
  }
  const float* p = row + r.a;
  return SelectAndLerp(r.o, k, f, [&](int j) { return hn::LoadU(d, p + j); });
}

// A column's rows are clamped to the image (height rows), then found in the plane through
// `ring` (a whole image, or the rows a rolling band keeps).
struct ColFetch {  // lane l reads plane(x + l, y + k_l) and the row after it
  Spread o;
  bool loads, fast;
  std::ptrdiff_t rows[kMaxSpread + 2];  // flat index of (x, clamped y + kmin + j), when loading
  int x, y, height;
  std::ptrdiff_t stride;
  RowRing ring;
};
HWY_INLINE ColFetch PlanCol(V offset, int x, int y, int height, std::ptrdiff_t stride,
                            const RowRing& ring, const RowOffsets& row_at, VI& k, V& f) {
  ColFetch c;
  c.o = SplitOffsets(offset, k, f);
  c.loads = c.o.spread <= kMaxSpread;
  c.fast = c.o.spread == 0;
  if (c.loads)
    for (int j = 0; j <= c.o.spread + 1; ++j) c.rows[j] = row_at(y + c.o.kmin + j) + x;
  c.x = x;
  c.y = y;
  c.height = height;
  c.stride = stride;
  c.ring = ring;
  return c;
}
// RowRing::slot for a vector of rows (each within the ring's rows).
HWY_INLINE VI RingSlot(const RowRing& ring, VI r) {
  const DI di;
  const VI s = hn::Add(r, hn::Set(di, ring.first_slot - ring.first_row));
  const VI rows = hn::Set(di, ring.rows);
  return hn::IfThenElse(hn::Lt(s, rows), s, hn::Sub(s, rows));
}
HWY_INLINE V FetchCol(const float* plane, const ColFetch& c, VI k, V f) {
  const D d;
  if (HWY_LIKELY(c.fast)) {
    const V a = hn::LoadU(d, plane + c.rows[0]), b = hn::LoadU(d, plane + c.rows[1]);
    return hn::MulAdd(f, hn::Sub(b, a), a);
  }
  if (!c.loads) {
    const DI di;
    const VI r = hn::Add(hn::Set(di, c.y), k);
    const VI s = hn::Set(di, static_cast<int>(c.stride)), col = hn::Iota(di, c.x);
    const VI ra = RingSlot(c.ring, ClampIndex(r, c.height));
    const VI rb = RingSlot(c.ring, ClampIndex(hn::Add(r, hn::Set(di, 1)), c.height));
    const V a = hn::GatherIndex(d, plane, hn::Add(hn::Mul(ra, s), col));
    const V b = hn::GatherIndex(d, plane, hn::Add(hn::Mul(rb, s), col));
    return hn::MulAdd(f, hn::Sub(b, a), a);
  }
  return SelectAndLerp(c.o, k, f, [&](int j) { return hn::LoadU(d, plane + c.rows[j]); });
}

HWY_INLINE bool SameLayout(ConstImageView a, ConstImageView b) {
  return a.width == b.width && a.height == b.height && a.stride == b.stride;
}

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#endif  // POSTFX_SIMD_FETCH_INL_H_
