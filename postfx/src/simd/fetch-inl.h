// Shared by every SIMD pass (included once per Highway target): fetching a row's samples at
// per-lane offsets. The blurs read at per-pixel offsets (the tap offset scaled by each pixel's
// own CoC), so lanes want different addresses. Gathers are slow, but CoC varies smoothly almost
// everywhere, so across one vector the integer part of an offset takes only a few values: then
// a few contiguous loads and selects fetch exactly what a gather would. Only where the integer
// parts spread further (depth edges) or run off the image do we gather. Both ways give
// bit-identical results.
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

HWY_INLINE bool SameLayout(ConstImageView a, ConstImageView b) {
  return a.width == b.width && a.height == b.height && a.stride == b.stride;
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
}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#endif  // POSTFX_SIMD_FETCH_INL_H_
