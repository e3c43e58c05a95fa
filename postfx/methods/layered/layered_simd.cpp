// The layered method's SIMD rows: the gather and the composite's slight-blur gather, the same
// math as layered_gather.glsl and layered_composite.glsl through layered.h's reference, a
// vector of pixels at a time. A vector never crosses a tile (8 quarter-res or 16 full-res
// pixels), so its lanes share the tile's reach and with it every sample offset: each sample is
// a contiguous load, no gather. Vectors whose samples would leave the image, and the cheap
// passes (downsample, tiles, dilate, and the sparse highlights and their splat), use the
// reference rows. Arithmetic is hn::Add, hn::Mul
// and so on, not operators, which SVE's sizeless vectors lack (see simd/common-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "methods/layered/layered_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "methods/layered/layered.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Mirrors common.glsl's sanitizeColor.
template <class D>
HWY_INLINE hn::Vec<D> SanitizeColor(D d, hn::Vec<D> v) {
  const hn::Vec<D> max = hn::Set(d, glsl::kMaxColor);
  return hn::IfThenZeroElse(hn::IsNaN(v), hn::Min(hn::Max(v, hn::Neg(max)), max));
}

// Mirrors sampling.glsl's lerpTaps: a + t (b - a).
template <class V>
HWY_INLINE V Lerp(V a, V b, V t) {
  return hn::Add(a, hn::Mul(t, hn::Sub(b, a)));
}

// Mirrors layered_common.glsl's layeredReachRadius and layeredSampleWeight; inv_spacing is
// 1 / max(spacing, 1), hoisted out of the loops.
template <class D>
HWY_INLINE hn::Vec<D> SampleWeight(D d, hn::Vec<D> sample_coc, hn::Vec<D> centre_coc,
                                   hn::Vec<D> centre_radius, float scale, hn::Vec<D> distance,
                                   float area, hn::Vec<D> inv_spacing, float unit_area) {
  const hn::Vec<D> r = hn::Mul(hn::Abs(sample_coc), hn::Set(d, scale));
  const hn::Vec<D> radius =
      hn::IfThenElse(hn::Gt(sample_coc, centre_coc), hn::Min(r, centre_radius), r);
  const hn::Vec<D> cover =
      hn::Min(hn::Max(hn::Add(hn::Mul(hn::Sub(radius, distance), inv_spacing), hn::Set(d, 0.5f)),
                      hn::Zero(d)),
              hn::Set(d, 1.0f));
  const hn::Vec<D> rr = hn::Max(radius, hn::Set(d, 0.5f));
  return hn::Div(hn::Mul(cover, hn::Set(d, area)), hn::Mul(hn::Mul(hn::Set(d, unit_area), rr), rr));
}

// Row qy of a plane from column qx, Lanes(d) values, 0 in the lanes off the image's left or
// right edge; and which lanes are on it. Vectors that straddle an edge stay SIMD this way.
template <class D>
HWY_INLINE hn::Vec<D> LoadClipped(D d, ConstImageView plane, int qx, int qy) {
  const int n = static_cast<int>(hn::Lanes(d));
  if (qx >= 0 && qx + n <= plane.width) return hn::LoadU(d, plane.row(qy) + qx);
  HWY_ALIGN float lane[2 * kLayeredTileHalf];
  for (int k = 0; k < n; ++k)
    lane[k] = qx + k >= 0 && qx + k < plane.width ? plane.row(qy)[qx + k] : 0.0f;
  return hn::Load(d, lane);
}
template <class D>
HWY_INLINE hn::Mask<D> LanesOnImage(D d, int qx, int width) {
  const hn::RebindToSigned<D> di;
  return hn::RebindMask(d, hn::And(hn::Gt(hn::Iota(di, qx), hn::Set(di, -1)),
                                   hn::Gt(hn::Set(di, width), hn::Iota(di, qx))));
}

// A sample's offset from the pixel and its aperture distances (far: upright, near: turned
// when the lens inverts near discs), the same for every pixel of a reach.
struct SampleOffset {
  int x, y;
  float far_distance, near_distance;
  float hole_weight;  // layeredHoleWeight
};

// The gather of the Lanes(d) quarter-res pixels from (x, y) on, whose tiles share one reach
// (so `offsets`, area and spacing). Per lane the same arithmetic whatever the vector's width.
template <class D>
HWY_INLINE void GatherVector(D d, const ConstRgbView& half, ConstImageView half_coc,
                             ConstImageView share, const LayeredHalf& out,
                             const std::vector<SampleOffset>& offsets, float area, float spacing,
                             float unit_area, bool inverts, int x, int y) {
  using V = hn::Vec<D>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = half_coc.width, h = half_coc.height;
  const V centre = hn::LoadU(d, half_coc.row(y) + x);
  const V centre_radius = hn::Mul(hn::Abs(centre), hn::Set(d, 0.25f));
  V nr = hn::Zero(d), ng = nr, nb = nr, nw = nr, nc = nr, fr = nr, fg = nr, fb = nr, fw = nr;
  V hr = nr, hg = nr, hb = nr, hw = nr;
  const V one = hn::Set(d, 1.0f), near_min = hn::Set(d, -glsl::kLayeredNearMinCoc);
  const V inv_spacing = hn::Set(d, 1.0f / std::max(spacing, 1.0f));
  for (const SampleOffset& o : offsets) {
    const int ox = o.x, oy = o.y;
    const int qx = x + ox, qy = y + oy;
    if (qy < 0 || qy >= h) continue;  // off the image for every lane: skipped, as the reference
    // A sample whose lanes straddle the image's left or right edge: the lanes off it load 0
    // and weigh nothing (the reference skips them), so the border needs no scalar pixels.
    const bool straddles = qx < 0 || qx + n > w;
    const auto on_image =
        straddles ? LanesOnImage(d, qx, w) : hn::FirstN(d, static_cast<std::size_t>(n));
    auto load = [&](ConstImageView plane) { return LoadClipped(d, plane, qx, qy); };
    const V far_dist = hn::Set(d, o.far_distance);
    const V sc = load(half_coc);
    const V dist =
        inverts ? hn::IfThenElse(hn::Lt(sc, hn::Zero(d)), hn::Set(d, o.near_distance), far_dist)
                : far_dist;
    const V wt = hn::IfThenElseZero(
        on_image, hn::Mul(load(share), SampleWeight(d, sc, centre, centre_radius, 0.25f, dist, area,
                                                    inv_spacing, unit_area)));
    const V r = load(half.c[0]);
    const V g = load(half.c[1]);
    const V b = load(half.c[2]);
    const auto is_near = hn::Le(sc, near_min);
    const V wn = hn::IfThenElseZero(is_near, wt), wf = hn::IfThenZeroElse(is_near, wt);
    const auto is_hole = hn::AndNot(is_near, on_image);  // on the image and not near
    nr = hn::Add(nr, hn::Mul(wn, r));
    ng = hn::Add(ng, hn::Mul(wn, g));
    nb = hn::Add(nb, hn::Mul(wn, b));
    nw = hn::Add(nw, wn);
    nc = hn::Add(nc, hn::Mul(wn, sc));
    fr = hn::Add(fr, hn::Mul(wf, r));
    fg = hn::Add(fg, hn::Mul(wf, g));
    fb = hn::Add(fb, hn::Mul(wf, b));
    fw = hn::Add(fw, wf);
    const V wh = hn::IfThenElseZero(is_hole, hn::Set(d, o.hole_weight));
    hr = hn::Add(hr, hn::Mul(wh, r));
    hg = hn::Add(hg, hn::Mul(wh, g));
    hb = hn::Add(hb, hn::Mul(wh, b));
    hw = hn::Add(hw, wh);
  }
  const V alpha = hn::Min(nw, one);
  const auto has_near = hn::Gt(nw, hn::Zero(d));
  const V k = hn::Div(alpha, nw);
  hn::StoreU(hn::IfThenElseZero(has_near, hn::Mul(nr, k)), d, out.near_rgb.c[0].row(y) + x);
  hn::StoreU(hn::IfThenElseZero(has_near, hn::Mul(ng, k)), d, out.near_rgb.c[1].row(y) + x);
  hn::StoreU(hn::IfThenElseZero(has_near, hn::Mul(nb, k)), d, out.near_rgb.c[2].row(y) + x);
  hn::StoreU(hn::IfThenElseZero(has_near, alpha), d, out.near_alpha.row(y) + x);
  hn::StoreU(hn::IfThenElseZero(has_near, hn::Div(nc, nw)), d, out.near_coc.row(y) + x);
  const auto has_far = hn::Gt(fw, hn::Set(d, 1e-6f));
  const auto has_hole = hn::Gt(hw, hn::Zero(d));
  const V* far[3] = {&fr, &fg, &fb};
  const V* hole[3] = {&hr, &hg, &hb};
  for (int ch = 0; ch < 3; ++ch) {
    const V c = hn::LoadU(d, half.c[ch].row(y) + x);
    const V v = hn::IfThenElse(has_far, hn::Div(*far[ch], fw),
                               hn::IfThenElse(has_hole, hn::Div(*hole[ch], hw), c));
    hn::StoreU(v, d, out.far_rgb.c[ch].row(y) + x);
  }
}

void GatherRows(const LayeredTables& t, const CocParams& lens, const ConstRgbView& half,
                ConstImageView half_coc, ConstImageView share, ConstImageView reach,
                const LayeredHalf& out, int y0, int y1) {
  // The shader's aperture functions, which depend on the offset alone: scalar, once a sample.
  glsl::LayeredGatherShader shape =
      ref::layered_gather_shader(t, lens, half, half_coc, share, reach);
  const float unit_area = shape.apertureArea();
  const bool inverts = t.lens_inversion != 0;
  if (t.cat_eye != 0.0f) {  // every sample's shape depends on its place: the reference rows
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < half_coc.width; ++x)
        ref::layered_gather(t, lens, half, half_coc, share, reach, out, x, y);
    return;
  }
  // One tile's pixels a vector; two tiles' where the vector holds 16 lanes (AVX-512, wide
  // SVE) and the neighbour tile has the same reach.
  const hn::CappedTag<float, kLayeredTileHalf> d;
  const hn::CappedTag<float, 2 * kLayeredTileHalf> d2;
  const int n = static_cast<int>(hn::Lanes(d)), n2 = static_cast<int>(hn::Lanes(d2));
  const int w = half_coc.width;
  const int ring_count = static_cast<int>(t.ring_x.size());
  // The samples for one reach, kept while the reach repeats.
  std::vector<SampleOffset> offsets;
  float table_reach = -1.0f, spacing = 1.0f, area = 1.0f;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < w;) {
      const int tx = x / kLayeredTileHalf, ty = y / kLayeredTileHalf;
      const float r_half = 0.5f * reach.at(tx, ty);
      if (r_half < 0.25f && x + n <= w) {  // an in-focus tile: no near layer, its own colour
        const auto zero = hn::Zero(d);
        hn::StoreU(zero, d, out.near_alpha.row(y) + x);
        hn::StoreU(zero, d, out.near_coc.row(y) + x);
        for (int ch = 0; ch < 3; ++ch) {
          hn::StoreU(zero, d, out.near_rgb.c[ch].row(y) + x);
          hn::StoreU(hn::LoadU(d, half.c[ch].row(y) + x), d, out.far_rgb.c[ch].row(y) + x);
        }
        x += n;
        continue;
      }
      if (r_half < 0.25f || x + n > w) {
        for (int i = x; i < std::min(x + n, w); ++i)
          ref::layered_gather(t, lens, half, half_coc, share, reach, out, i, y);
        x += n;
        continue;
      }
      if (r_half != table_reach) {  // neighbouring tiles mostly share the dilated reach
        table_reach = r_half;
        const int dense = static_cast<int>(std::floor(r_half + 0.5f));
        const int side = 2 * dense + 1;
        const bool texels = side * side <= ring_count;
        const int count = texels ? side * side : ring_count;
        spacing = texels ? 1.0f : r_half / static_cast<float>(t.rings);
        area = texels ? 1.0f : glsl::layeredSampleArea(spacing);
        offsets.resize(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) {
          SampleOffset& o = offsets[static_cast<std::size_t>(i)];
          if (texels) {
            o.x = i % side - dense;
            o.y = i / side - dense;
          } else {
            const std::size_t k = static_cast<std::size_t>(i);
            o.x = static_cast<int>(std::floor(t.ring_x[k] * r_half + 0.5f));
            o.y = static_cast<int>(std::floor(t.ring_y[k] * r_half + 0.5f));
          }
          const glm::vec2 offset(static_cast<float>(o.x), static_cast<float>(o.y));
          o.far_distance = shape.apertureDistance(offset, false, glm::vec2(0.0f));
          o.near_distance =
              inverts ? shape.apertureDistance(offset, true, glm::vec2(0.0f)) : o.far_distance;
          o.hole_weight = glsl::layeredHoleWeight(offset, std::max(spacing, 1.0f));
        }
      }
      const bool pair = n2 == 2 * n && n == kLayeredTileHalf && x + n2 <= w &&
                        tx + 1 < reach.width && 0.5f * reach.at(tx + 1, ty) == r_half;
      if (pair) {
        GatherVector(d2, half, half_coc, share, out, offsets, area, spacing, unit_area, inverts, x,
                     y);
        x += n2;
      } else {
        GatherVector(d, half, half_coc, share, out, offsets, area, spacing, unit_area, inverts, x,
                     y);
        x += n;
      }
    }
  }
}

// layeredFarShare, op for op.
template <class D>
HWY_INLINE hn::Vec<D> FarShare(D d, hn::Vec<D> c) {
  return hn::Min(hn::Max(hn::Div(hn::Sub(hn::Abs(c), hn::Set(d, glsl::kLayeredSlightFrom)),
                                 hn::Set(d, glsl::kLayeredSlightTo - glsl::kLayeredSlightFrom)),
                         hn::Zero(d)),
                 hn::Set(d, 1.0f));
}

// layeredBehindNearPixel's sums for one vector of pixels: the colour sums, the far layer's
// weight and the total weight, Lanes(d) values each in sums[0] to sums[4]. Its own function so a
// profile shows its cost apart from the composite's (fence f/8 at 1920x1080: a tenth of the
// chain's samples).
template <class D>
HWY_NOINLINE void FillBehindNear(D d, const ConstRgbView& color, ConstImageView coc, int x, int y,
                                 hn::Mask<D> near_pixel, hn::Mask<D> all_lanes,
                                 float (*sums)[2 * kLayeredTileHalf]) {
  using V = hn::Vec<D>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = coc.width, h = coc.height;
  const V one = hn::Set(d, 1.0f);
  // Named vectors, not arrays: SVE's vectors cannot be array elements.
  V fill_r = hn::Zero(d), fill_g = fill_r, fill_b = fill_r;
  V fill_far = hn::Set(d, glsl::kLayeredFillFarWeight), fill_w = fill_far;
  // Each lane keeps the first pixel found on an axis (its CoC, colour and weight) under masks;
  // the loop leaves an axis only when every lane is done, and skips a step's colour loads when
  // no lane takes it. A search that stopped for each lane on its own waited on each load in
  // turn (measured three times slower). Each axis then adds what it found as the reference does.
  const bool columns_inside =
      x - glsl::kLayeredFillReach >= 0 && x + n + glsl::kLayeredFillReach <= w;
  const V near_limit = hn::Set(d, -glsl::kLayeredNearMinCoc);
  for (int axis = 0; axis < 4; ++axis) {
    const glm::ivec2 step = glsl::layeredFillStep(axis);
    // Lanes done on this axis: found, off the image, or not near pixels at all.
    auto done = hn::Not(near_pixel);
    auto found = hn::FirstN(d, 0);  // no lane (this Highway has no MaskFalse)
    // (On x86 an array here, indexed in a loop, had stayed on the stack, its masked stores the
    // function's hottest instruction in perf.)
    V found_coc = hn::Zero(d), found_w = found_coc, found_r = found_coc, found_g = found_coc,
      found_b = found_coc;
    for (int k = 1; k <= glsl::kLayeredFillReach; ++k) {
      const int qx = x + k * step.x, qy = y + k * step.y;
      if (qy < 0 || qy >= h) break;  // off the image for every lane
      const bool inside = step.x == 0 || columns_inside;
      auto load = [&](ConstImageView plane) {
        return inside ? hn::LoadU(d, plane.row(qy) + qx) : LoadClipped(d, plane, qx, qy);
      };
      const auto on_image = inside ? all_lanes : LanesOnImage(d, qx, w);
      const V qc = load(coc);
      const auto take = hn::AndNot(done, hn::And(on_image, hn::Gt(qc, near_limit)));
      done = hn::Or(done, hn::Or(take, hn::Not(on_image)));
      found = hn::Or(found, take);
      found_coc = hn::IfThenElse(take, qc, found_coc);
      found_w = hn::IfThenElse(take, hn::Set(d, 1.0f / static_cast<float>(k * k)), found_w);
      if (hn::AllFalse(d, take)) continue;
      found_r = hn::IfThenElse(take, load(color.c[0]), found_r);
      found_g = hn::IfThenElse(take, load(color.c[1]), found_g);
      found_b = hn::IfThenElse(take, load(color.c[2]), found_b);
      if (hn::AllTrue(d, done)) break;
    }
    const V qt = FarShare(d, found_coc);
    const V sharp_w = hn::Mul(found_w, hn::Sub(one, qt));
    auto add = [&](V& sum, V found_color) {
      sum =
          hn::Add(sum, hn::IfThenElseZero(found, hn::Mul(sharp_w, SanitizeColor(d, found_color))));
    };
    add(fill_r, found_r);
    add(fill_g, found_g);
    add(fill_b, found_b);
    fill_far = hn::Add(fill_far, hn::IfThenElseZero(found, hn::Mul(found_w, qt)));
    fill_w = hn::Add(fill_w, hn::IfThenElseZero(found, found_w));
  }
  hn::Store(fill_r, d, sums[0]);
  hn::Store(fill_g, d, sums[1]);
  hn::Store(fill_b, d, sums[2]);
  hn::Store(fill_far, d, sums[3]);
  hn::Store(fill_w, d, sums[4]);
}

void CompositeRows(const LayeredTables& t, const ConstRgbView& color, ConstImageView coc,
                   ConstImageView reach, const ConstLayeredHalf& layers, const RgbView& out, int y0,
                   int y1) {
  const hn::CappedTag<float, 2 * kLayeredTileHalf> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = coc.width, h = coc.height;
  const int hw = layers.near_alpha.width, hh = layers.near_alpha.height;
  HWY_ALIGN float slight[3][2 * kLayeredTileHalf] = {};  // read only where some lane needs it
  // The two quarter-res rows a full-res row blends, spread to full-res width block by block as
  // the blend first needs them: plane k's texel left (bilinearTaps' lo.x) and right (hi.x) of
  // each pixel at 2k w and (2k + 1) w, so the blend loads lanes instead of gathering them.
  enum { kNearRgb = 0, kNearAlpha = 3, kFarRgb = 4, kHalfCoc = 7, kSpreadPlanes = 8 };
  const std::array<ConstImageView, kSpreadPlanes> planes = {
      layers.near_rgb.c[0], layers.near_rgb.c[1], layers.near_rgb.c[2], layers.near_alpha,
      layers.far_rgb.c[0],  layers.far_rgb.c[1],  layers.far_rgb.c[2],  layers.half_coc};
  std::vector<std::int32_t> spread_lo(static_cast<std::size_t>(w)), spread_hi(spread_lo.size());
  std::vector<float> spread_fx(spread_lo.size());
  for (int x = 0; x < w; ++x) {
    const int i = x / 2 + ((x & 1) != 0 ? 0 : -1);
    spread_lo[static_cast<std::size_t>(x)] = std::clamp(i, 0, hw - 1);
    spread_hi[static_cast<std::size_t>(x)] = std::clamp(i + 1, 0, hw - 1);
    spread_fx[static_cast<std::size_t>(x)] = (x & 1) != 0 ? 0.25f : 0.75f;
  }
  struct SpreadRow {
    int row = -1;
    std::vector<float> values;
    std::vector<char> filled;  // per block of n pixels
  };
  SpreadRow spread[2];
  // Slot `which`'s pointer to quarter-res row q with block x filled; `other` is the row the
  // other slot must keep.
  auto spread_block = [&](int which, int q, int other, int x) -> const float* {
    SpreadRow* r = nullptr;
    for (SpreadRow& s : spread)
      if (s.row == q) r = &s;
    if (!r) {
      r = &spread[spread[which].row == other ? 1 - which : which];
      r->row = q;
      r->values.resize(static_cast<std::size_t>(2 * kSpreadPlanes) * w);
      r->filled.assign(static_cast<std::size_t>((w + n - 1) / n), 0);
    }
    char& done = r->filled[static_cast<std::size_t>(x / n)];
    if (!done) {
      done = 1;
      const bool whole = x + n <= w;
      const hn::RebindToSigned<decltype(d)> di;
      // Away from the row's ends a block's texels are the n from x / 2 - 1 on, each twice
      // (lane j takes texel (j + 1) / 2 on the left, one more on the right): one load and two
      // permutes instead of two gathers, which are slow on some CPUs (on Zen 5 a 16-lane
      // gather takes 20-28 cycles; these gathers were half the composite's time).
      const int first = x / 2 - 1;
      const bool interior = whole && n >= 4 && first >= 0 && first + n <= hw;
      for (int k = 0; k < kSpreadPlanes; ++k) {
        const float* src = planes[static_cast<std::size_t>(k)].row(q);
        float* lo = r->values.data() + static_cast<std::ptrdiff_t>(2 * k) * w;
        float* hi = lo + w;
        if (interior) {
          // Made here, not once above: with fewer than 4 lanes the right-hand indices would
          // leave the vector, which Highway's debug builds reject even unused.
          const auto left =
              hn::IndicesFromVec(d, hn::ShiftRight<1>(hn::Add(hn::Iota(di, 0), hn::Set(di, 1))));
          const auto right =
              hn::IndicesFromVec(d, hn::ShiftRight<1>(hn::Add(hn::Iota(di, 0), hn::Set(di, 3))));
          const auto texels = hn::LoadU(d, src + first);
          hn::StoreU(hn::TableLookupLanes(texels, left), d, lo + x);
          hn::StoreU(hn::TableLookupLanes(texels, right), d, hi + x);
          continue;
        }
        if (whole) {  // a gather per plane and side instead of 2 n scalar copies
          hn::StoreU(hn::GatherIndex(d, src, hn::LoadU(di, spread_lo.data() + x)), d, lo + x);
          hn::StoreU(hn::GatherIndex(d, src, hn::LoadU(di, spread_hi.data() + x)), d, hi + x);
          continue;
        }
        for (int i = x; i < w; ++i) {
          lo[i] = src[spread_lo[static_cast<std::size_t>(i)]];
          hi[i] = src[spread_hi[static_cast<std::size_t>(i)]];
        }
      }
    }
    return r->values.data();
  };
  // The slight gather's tap distances (the float square root the reference takes per tap),
  // for |dx| and |dy| up to the largest dense reach.
  const int slight_max = static_cast<int>(std::floor(glsl::kLayeredSlightMaxRadius + 0.5f));
  std::vector<float> tap_dists(
      static_cast<std::size_t>((2 * slight_max + 1) * (2 * slight_max + 1)));
  for (int dy = -slight_max; dy <= slight_max; ++dy)
    for (int dx = -slight_max; dx <= slight_max; ++dx)
      tap_dists[static_cast<std::size_t>((dy + slight_max) * (2 * slight_max + 1) + dx +
                                         slight_max)] =
          std::sqrt(static_cast<float>(dx * dx + dy * dy));
  const auto all_lanes = hn::FirstN(d, static_cast<std::size_t>(n));
  // Whether a colour row needs no sanitising (every value finite and within kMaxColor, where
  // SanitizeColor returns it unchanged), found when a tap first reads it; -1: not yet known.
  std::vector<signed char> row_clean(static_cast<std::size_t>(h), -1);
  const V max_color = hn::Set(d, glsl::kMaxColor);
  auto clean = [&](int qy) {
    signed char& known = row_clean[static_cast<std::size_t>(qy)];
    if (known < 0) {
      bool ok = true;
      for (int ch = 0; ch < 3 && ok; ++ch) {
        const float* row = color.c[ch].row(qy);
        int i = 0;
        for (; i + n <= w && ok; i += n)  // Le is false for NaN
          ok = hn::AllTrue(d, hn::Le(hn::Abs(hn::LoadU(d, row + i)), max_color));
        for (; i < w && ok; ++i) ok = std::abs(row[i]) <= glsl::kMaxColor;
      }
      known = ok ? 1 : 0;
    }
    return known == 1;
  };
  for (int y = y0; y < y1; ++y) {
    // Whether every row the slight gather's taps can read from here is clean (their colours
    // then skip SanitizeColor, which would return them unchanged), found when first needed.
    int taps_clean = -1;
    // layeredTaps along y: the row's quarter-res rows and fraction, as sampling.glsl's
    // bilinearTaps gives them.
    const int iy = y / 2 + ((y & 1) != 0 ? 0 : -1);
    const int row_lo = std::clamp(iy, 0, hh - 1), row_hi = std::clamp(iy + 1, 0, hh - 1);
    const float row_f = (y & 1) != 0 ? 0.25f : 0.75f;
    for (int x = 0; x < w; x += n) {
      const float r_full = reach.at(x / (2 * kLayeredTileHalf), y / (2 * kLayeredTileHalf));
      const int dense =
          static_cast<int>(std::floor(std::min(r_full, glsl::kLayeredSlightMaxRadius) + 0.5f));
      if (x + n > w) {  // the row's part vector
        for (int i = x; i < std::min(x + n, w); ++i)
          ref::layered_composite(t, color, coc, reach, layers, out, i, y);
        continue;
      }
      if (r_full < 0.5f) {  // an in-focus tile: a copy, sanitised
        for (int ch = 0; ch < 3; ++ch)
          hn::StoreU(SanitizeColor(d, hn::LoadU(d, color.c[ch].row(y) + x)), d,
                     out.c[ch].row(y) + x);
        continue;
      }
      // The row the slight gather and the fill will first read a few rows on: its lines are
      // fetched now, where the hardware, which sees only this pixel's scattered taps, would
      // wait for each (measured: the vertical fill cost twice the horizontal without it).
      if (const int ahead = y + std::max(glsl::kLayeredFillReach, slight_max) + 1; ahead < h) {
        hwy::Prefetch(coc.row(ahead) + x);
        for (int ch = 0; ch < 3; ++ch) hwy::Prefetch(color.c[ch].row(ahead) + x);
      }
      const V c = hn::LoadU(d, coc.row(y) + x);
      const V c_radius = hn::Mul(hn::Abs(c), hn::Set(d, 0.5f));
      // The near layer's own pixels take what it hides (FillBehindNear), never the slight blur.
      const auto near_pixel = hn::Le(c, hn::Set(d, -glsl::kLayeredNearMinCoc));
      // The full-res gather of slight blur, for every lane (the lanes that need none ignore it),
      // unless no lane needs it: blurred past kLayeredSlightTo, a pixel takes the far layer alone.
      const auto slight_lane =
          hn::AndNot(near_pixel, hn::Lt(hn::Abs(c), hn::Set(d, glsl::kLayeredSlightTo)));
      const bool slight_needed = !hn::AllFalse(d, slight_lane);
      if (slight_needed) {
        V sr = hn::Zero(d), sg = sr, sb = sr, sw = sr, others = sr;
        const V near_min = hn::Set(d, -glsl::kLayeredNearMinCoc);
        // No sample reaches a slight lane's pixel from farther than max(|CoC|, the near
        // layer's least CoC) / 2 + half a pixel: one behind it is clamped to the pixel's radius,
        // one before it and not near is no blurrier than kLayeredNearMinCoc or the pixel. Taps
        // beyond every lane's bound weigh exactly 0, so leaving them out changes no sum.
        const V slight_radius = hn::IfThenElseZero(
            slight_lane,
            hn::Mul(hn::Max(hn::Abs(c), hn::Set(d, glsl::kLayeredNearMinCoc)), hn::Set(d, 0.5f)));
        const float tap_limit = hn::GetLane(hn::MaxOfLanes(d, slight_radius)) + 0.5f + 0.01f;
        // One tap's weight and sums; `clip`: only the lanes of `on_image` count.
        // `sanitize`: std::true_type, or std::false_type for colours known clean.
        const auto add_tap = [&](auto sanitize, V qc, float tap_dist, V r, V g, V b, bool centre,
                                 bool clip, hn::Mask<decltype(d)> on_image) {
          if constexpr (decltype(sanitize)::value) {
            r = SanitizeColor(d, r);
            g = SanitizeColor(d, g);
            b = SanitizeColor(d, b);
          }
          V wt = hn::IfThenZeroElse(hn::Le(qc, near_min),
                                    SampleWeight(d, qc, c, c_radius, 0.5f, hn::Set(d, tap_dist),
                                                 1.0f, hn::Set(d, 1.0f), 3.14159265f));
          if (clip) wt = hn::IfThenElseZero(on_image, wt);
          sr = hn::Add(sr, hn::Mul(wt, r));
          sg = hn::Add(sg, hn::Mul(wt, g));
          sb = hn::Add(sb, hn::Mul(wt, b));
          sw = hn::Add(sw, wt);
          if (!centre) others = hn::Add(others, wt);
        };
        // Where every tap of a row lies on the image for every lane (all but the frame's left
        // and right edges), its taps are plain loads along four row pointers.
        const bool columns_inside = x - dense >= 0 && x + n + dense <= w;
        for (int dy = -dense; dy <= dense; ++dy) {
          const int qy = y + dy;
          // A row off the image is off it for every lane: skipped, as the reference skips it.
          if (qy < 0 || qy >= h) continue;
          const float* dist_row = tap_dists.data() + (dy + slight_max) * (2 * slight_max + 1);
          if (columns_inside) {
            const float* qc_at = coc.row(qy) + x;
            const float* r_at = color.c[0].row(qy) + x;
            const float* g_at = color.c[1].row(qy) + x;
            const float* b_at = color.c[2].row(qy) + x;
            auto taps = [&](auto sanitize) {
              for (int dx = -dense; dx <= dense; ++dx) {
                const float tap_dist = dist_row[dx + slight_max];
                if (tap_dist >= tap_limit) continue;
                add_tap(sanitize, hn::LoadU(d, qc_at + dx), tap_dist, hn::LoadU(d, r_at + dx),
                        hn::LoadU(d, g_at + dx), hn::LoadU(d, b_at + dx), dx == 0 && dy == 0, false,
                        all_lanes);
              }
            };
            if (taps_clean < 0) {
              taps_clean = 1;
              for (int ry = std::max(y - slight_max, 0); ry <= std::min(y + slight_max, h - 1);
                   ++ry)
                if (!clean(ry)) taps_clean = 0;
            }
            if (taps_clean == 1)
              taps(std::false_type{});
            else
              taps(std::true_type{});
            continue;
          }
          for (int dx = -dense; dx <= dense; ++dx) {
            const float tap_dist = dist_row[dx + slight_max];
            if (tap_dist >= tap_limit) continue;
            // Lanes of a tap that straddles the left or right edge load 0 and weigh 0, as the
            // reference skips them (a CoC of 0 at a pixel's distance would weigh 0 too; the mask
            // does not rely on it).
            const int qx = x + dx;
            auto load = [&](ConstImageView plane) { return LoadClipped(d, plane, qx, qy); };
            add_tap(std::true_type{}, load(coc), tap_dist, load(color.c[0]), load(color.c[1]),
                    load(color.c[2]), dx == 0 && dy == 0, true, LanesOnImage(d, qx, w));
          }
        }
        // Nothing else reaches a lane's pixel: itself, exactly, as the reference.
        const auto has = hn::Gt(others, hn::Zero(d));
        const V* sums[3] = {&sr, &sg, &sb};
        for (int ch = 0; ch < 3; ++ch) {
          const V sharp = SanitizeColor(d, hn::LoadU(d, color.c[ch].row(y) + x));
          hn::Store(hn::IfThenElse(has, hn::Div(*sums[ch], sw), sharp), d, slight[ch]);
        }
      }
      // The layers' upsampling (layeredTaps: the texel pair either side of each lane's pixel,
      // with the reference's fractions and clamping, from the spread rows) and the blend, op
      // for op as the reference does them.
      const float* lo_row = spread_block(0, row_lo, row_hi, x);
      const float* hi_row = spread_block(1, row_hi, row_lo, x);
      const V fx = hn::LoadU(d, spread_fx.data() + x);
      const V fy = hn::Set(d, row_f);
      // Plane k's texel at (lo or hi row, lo or hi column) of every lane.
      auto tap = [&](int k, bool hi_y, bool hi_x) {
        return hn::LoadU(d, (hi_y ? hi_row : lo_row) + (2 * k + (hi_x ? 1 : 0)) * w + x);
      };
      auto bilinear = [&](int k) {
        return Lerp(Lerp(tap(k, false, false), tap(k, false, true), fx),
                    Lerp(tap(k, true, false), tap(k, true, true), fx), fy);
      };
      const V near_a = bilinear(kNearAlpha);
      // The far taps, weighed by bilinear weight times CoC likeness (layeredFarTap).
      const V one = hn::Set(d, 1.0f);
      const V like_scale = hn::Add(one, hn::Mul(hn::Set(d, 0.5f), hn::Abs(c)));
      auto far_weight = [&](bool hi_y, bool hi_x, V bw) {
        const V like = hn::Max(
            hn::Sub(one, hn::Div(hn::Abs(hn::Sub(tap(kHalfCoc, hi_y, hi_x), c)), like_scale)),
            hn::Set(d, 1e-3f));
        return hn::Mul(bw, like);
      };
      const V gx = hn::Sub(one, fx), gy = hn::Sub(one, fy);
      const V w00 = far_weight(false, false, hn::Mul(gx, gy));
      const V w10 = far_weight(false, true, hn::Mul(fx, gy));
      const V w01 = far_weight(true, false, hn::Mul(gx, fy));
      const V w11 = far_weight(true, true, hn::Mul(fx, fy));
      const V far_w = hn::Add(hn::Add(hn::Add(w00, w10), w01), w11);
      const V tt = FarShare(d, c);
      // (The near layer's own pixels have no slight blur of their own: their lanes of `slight`
      // are left from earlier vectors, so they are left out here.)
      const auto some_slight = hn::AndNot(near_pixel, hn::Lt(tt, one));
      const auto some_far = hn::Gt(tt, hn::Zero(d));
      const V keep = hn::Sub(one, near_a);
      // layeredBehindNearPixel for the near layer's own pixels, unless the near layer hides all
      // of them (keep 0: the base is multiplied by 0, so leaving it out changes nothing).
      const bool fill_needed = !hn::AllFalse(d, hn::And(near_pixel, hn::Gt(keep, hn::Zero(d))));
      HWY_ALIGN float fill[5][2 * kLayeredTileHalf];
      if (fill_needed) FillBehindNear(d, color, coc, x, y, near_pixel, all_lanes, fill);
      for (int ch = 0; ch < 3; ++ch) {
        const int f = kFarRgb + ch;
        const V far_sum = hn::Add(
            hn::Add(hn::Add(hn::Mul(w00, tap(f, false, false)), hn::Mul(w10, tap(f, false, true))),
                    hn::Mul(w01, tap(f, true, false))),
            hn::Mul(w11, tap(f, true, true)));
        const V far = hn::Div(far_sum, far_w);
        V base = hn::IfThenElseZero(some_slight, hn::Load(d, slight[ch]));
        base = hn::IfThenElse(some_far, hn::Add(hn::Mul(base, hn::Sub(one, tt)), hn::Mul(far, tt)),
                              base);
        if (fill_needed)
          base = hn::IfThenElse(
              near_pixel,
              hn::Div(hn::Add(hn::Load(d, fill[ch]), hn::Mul(hn::Load(d, fill[3]), far)),
                      hn::Load(d, fill[4])),
              base);
        const V near = bilinear(kNearRgb + ch);
        hn::StoreU(hn::Add(near, hn::Mul(keep, base)), d, out.c[ch].row(y) + x);
      }
    }
  }
}

// layered_downsample.glsl's block foreground, a vector of quarter-res pixels at a time: the
// block's even and odd full-res columns deinterleaved from two rows, summed in the shader's
// order a, b, c, d (adding 0 for a pixel left out changes no sum). The last quarter-res column
// of an odd-width frame clamps its block, so it and the row's tail use the reference.
void DownsampleRows(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                    ImageView half_coc, ImageView share, int y0, int y1) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int hw = half_coc.width, full_w = coc.width, full_h = coc.height;
  const int simd_end = (full_w / 2) / n * n;  // blocks wholly inside the frame, whole vectors
  const V two = hn::Set(d, 2.0f), halve = hn::Set(d, 0.5f), quarter = hn::Set(d, 0.25f);
  const V one = hn::Set(d, 1.0f);
  for (int y = y0; y < y1; ++y) {
    const int lo_y = 2 * y, hi_y = std::min(lo_y + 1, full_h - 1);
    for (int x = 0; x < simd_end; x += n) {
      // Plane row r's even (a or c) and odd (b or d) full-res pixels of the vector's blocks.
      auto pair = [&](ConstImageView plane, int row, V& even, V& odd) {
        hn::LoadInterleaved2(d, plane.row(row) + 2 * x, even, odd);
      };
      V ca, cb, cc, cd;
      pair(coc, lo_y, ca, cb);
      pair(coc, hi_y, cc, cd);
      const V front = hn::Min(hn::Min(ca, cb), hn::Min(cc, cd));
      const V limit = hn::Add(front, hn::Max(two, hn::Mul(halve, hn::Abs(front))));
      const auto ma = hn::Le(ca, limit), mb = hn::Le(cb, limit), mc = hn::Le(cc, limit),
                 md = hn::Le(cd, limit);
      auto sum4 = [&](V a, V b, V c, V e) {
        V sum = hn::Add(hn::Zero(d), hn::IfThenElseZero(ma, a));
        sum = hn::Add(sum, hn::IfThenElseZero(mb, b));
        sum = hn::Add(sum, hn::IfThenElseZero(mc, c));
        return hn::Add(sum, hn::IfThenElseZero(md, e));
      };
      const V count = sum4(one, one, one, one);
      for (int ch = 0; ch < 3; ++ch) {
        V a, b, c, e;
        pair(color.c[ch], lo_y, a, b);
        pair(color.c[ch], hi_y, c, e);
        const V sum = sum4(SanitizeColor(d, a), SanitizeColor(d, b), SanitizeColor(d, c),
                           SanitizeColor(d, e));
        hn::StoreU(hn::Div(sum, count), d, half.c[ch].row(y) + x);
      }
      hn::StoreU(hn::Div(sum4(ca, cb, cc, cd), count), d, half_coc.row(y) + x);
      hn::StoreU(hn::Mul(quarter, count), d, share.row(y) + x);
    }
    for (int x = simd_end; x < hw; ++x)
      ref::layered_downsample(color, coc, half, half_coc, share, x, y);
  }
}

// layered_tiles.glsl's min and max CoC per tile: each column's over the tile's rows a vector at
// a time, then across the tile's columns. Min and max are exact, so the order is free.
void TilesRows(ConstImageView coc, ImageView tile_min, ImageView tile_max, int y0, int y1) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = coc.width, h = coc.height, tile = glsl::kLayeredTile;
  std::vector<float> col_min(static_cast<std::size_t>(w)), col_max(col_min.size());
  for (int ty = y0; ty < y1; ++ty) {
    const int row0 = ty * tile, row1 = std::min(row0 + tile, h);
    int x = 0;
    for (; x + n <= w; x += n) {
      V lo = hn::Zero(d), hi = lo;  // the shader starts both at 0
      for (int y = row0; y < row1; ++y) {
        const V c = hn::LoadU(d, coc.row(y) + x);
        lo = hn::Min(lo, c);
        hi = hn::Max(hi, c);
      }
      hn::StoreU(lo, d, col_min.data() + x);
      hn::StoreU(hi, d, col_max.data() + x);
    }
    for (; x < w; ++x) {
      float lo = 0.0f, hi = 0.0f;
      for (int y = row0; y < row1; ++y) {
        lo = std::min(lo, coc.row(y)[x]);
        hi = std::max(hi, coc.row(y)[x]);
      }
      col_min[static_cast<std::size_t>(x)] = lo;
      col_max[static_cast<std::size_t>(x)] = hi;
    }
    for (int tx = 0; tx < tile_min.width; ++tx) {
      const auto first = col_min.begin() + tx * tile;
      const auto last = col_min.begin() + std::min((tx + 1) * tile, w);
      tile_min.at(tx, ty) = *std::min_element(first, last);
      tile_max.at(tx, ty) = *std::max_element(col_max.begin() + (first - col_min.begin()),
                                              col_max.begin() + (last - col_min.begin()));
    }
  }
}

// aperture.glsl's apertureDistance without the cat-eye, for the offsets (dx, dy) in the lanes:
// the same arithmetic per lane, with apertureSideNormal and apertureApothem hoisted.
struct ApertureLanes {
  int blades;
  float ratio, apothem;
  float normal_x[16], normal_y[16];
};
ApertureLanes aperture_lanes(glsl::LayeredHighlightShader& s) {
  ApertureLanes a{s.u_apertureBlades, s.u_apertureRatio, 1.0f, {}, {}};
  if (a.blades < 3) return a;
  a.apothem = s.apertureApothem();
  for (int k = 0; k < a.blades && k < 16; ++k) {
    const glm::vec2 n = s.apertureSideNormal(k);
    a.normal_x[k] = n.x;
    a.normal_y[k] = n.y;
  }
  return a;
}
template <class D>
HWY_INLINE hn::Vec<D> ApertureDistanceLanes(D d, const ApertureLanes& a, hn::Vec<D> dx,
                                            hn::Vec<D> dy, bool turned) {
  using V = hn::Vec<D>;
  const V ux = turned ? dx : hn::Neg(dx);
  const V uy = turned ? hn::Neg(dy) : dy;
  const V x = hn::Mul(ux, hn::Set(d, a.ratio));
  if (a.blades < 3) return hn::Sqrt(hn::Add(hn::Mul(x, x), hn::Mul(uy, uy)));
  V along = hn::Add(hn::Mul(x, hn::Set(d, a.normal_x[0])), hn::Mul(uy, hn::Set(d, a.normal_y[0])));
  for (int k = 1; k < a.blades; ++k)
    along = hn::Max(along, hn::Add(hn::Mul(x, hn::Set(d, a.normal_x[k])),
                                   hn::Mul(uy, hn::Set(d, a.normal_y[k]))));
  return hn::Div(along, hn::Set(d, a.apothem));
}

// layered.cpp's splat_rows, the pixels of one tile row a vector at a time: they share the
// tile's list of highlights, whose aperture distances to them (each from its place within its
// texel) are taken a vector at a time. Per lane the reference's arithmetic in its order, so
// the result is the same to the bit.
void SplatRows(const LayeredTables& t, const CocParams& lens, ConstImageView half_coc,
               ConstImageView share, ConstImageView reach, const LayeredHighlights& h,
               const LayeredHalf& out, int y0, int y1) {
  if (t.cat_eye != 0.0f) {  // the cat-eye's discs: the reference rows
    layered_reference_kernels().splat(t, lens, half_coc, share, reach, h, out, y0, y1);
    return;
  }
  // The reference's functions for what is per lane and rare: a far highlight's visibility past
  // the near layer, and the row's part tile.
  glsl::LayeredHighlightShader s = ref::layered_splat_shader(t, lens, half_coc, share);
  const ApertureLanes aperture = aperture_lanes(s);
  const hn::CappedTag<float, kLayeredTileHalf> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = half_coc.width, tiles_x = (w + kLayeredTileHalf - 1) / kLayeredTileHalf;
  const V lane_index = hn::Iota(d, 0.0f);
  const V quarter = hn::Set(d, 0.25f), half = hn::Set(d, 0.5f), zero = hn::Zero(d),
          one = hn::Set(d, 1.0f);
  for (int y = y0; y < y1; ++y) {
    const int ty = y / kLayeredTileHalf;
    for (int x = 0; x < w; x += n) {
      const int tile = ty * tiles_x + x / kLayeredTileHalf;
      const int first = h.tile_first[static_cast<std::size_t>(tile)];
      const int last = h.tile_first[static_cast<std::size_t>(tile) + 1];
      if (first == last || 0.5f * reach.at(x / kLayeredTileHalf, ty) < 0.25f) continue;
      if (x + n > w) {  // the row's part tile: the reference's pixels
        for (int i = x; i < w; ++i) ref::layered_splat(s, half_coc, reach, h, out, i, y);
        break;
      }
      const V centre = hn::LoadU(d, half_coc.row(y) + x);
      const V centre_radius = hn::Mul(hn::Abs(centre), quarter);
      const auto centre_near = hn::Le(centre, hn::Set(d, -glsl::kLayeredNearMinCoc));
      const auto covered = hn::Gt(hn::LoadU(d, out.near_alpha.row(y) + x), zero);
      const bool any_covered = !hn::AllFalse(d, covered);
      V nr = zero, ng = zero, nb = zero, fr = zero, fg = zero, fb = zero;
      for (int k = first; k < last; ++k) {
        const LayeredHighlight& l =
            h.all[static_cast<std::size_t>(h.items[static_cast<std::size_t>(k)])];
        // Beyond the disc's radius + 1 in x or y no lane is reached (its cover is 0 there).
        const int dy = l.y - y, dx0 = l.x - x;  // dx0: the first lane's offset
        const float bound = std::abs(l.coc) * 0.25f + 1.0f;
        if (static_cast<float>(std::abs(dy)) > bound || static_cast<float>(-dx0) > bound ||
            static_cast<float>(dx0 - (n - 1)) > bound)
          continue;
        const bool turned = t.lens_inversion != 0 && l.coc < 0.0f;
        // vec2(at - p) + offset, lane k's p = (x + k, y).
        const V ox = hn::Add(hn::Sub(hn::Set(d, static_cast<float>(dx0)), lane_index),
                             hn::Set(d, l.offset_x));
        const V oy = hn::Set(d, static_cast<float>(dy) + l.offset_y);
        const V dist = ApertureDistanceLanes(d, aperture, ox, oy, turned);
        // layeredSplatWeight's radius (layeredReachRadius(l.coc, centre, 0.25) but for a far
        // highlight at a near pixel) and layeredSplatCover, per lane.
        const bool far = l.coc > -glsl::kLayeredNearMinCoc;
        const V r = hn::Set(d, std::abs(l.coc) * 0.25f);
        auto clamped = hn::Lt(centre, hn::Set(d, l.coc));
        if (far) clamped = hn::AndNot(centre_near, clamped);
        const V radius = hn::IfThenElse(clamped, hn::Min(r, centre_radius), r);
        const V cover = hn::Min(hn::Max(hn::Add(hn::Sub(radius, dist), half), zero), one);
        V wt = hn::Div(hn::Mul(hn::Set(d, l.share), cover), hn::Set(d, l.total));
        if (far && any_covered) {
          // The covered lanes' weight times what they see past the near layer, to the near
          // layer; the others' to the far layer, as below.
          HWY_ALIGN float lane_wt[kLayeredTileHalf];
          hn::Store(hn::IfThenElseZero(covered, wt), d, lane_wt);
          for (int k = 0; k < n; ++k)
            if (lane_wt[k] != 0.0f)
              lane_wt[k] *= s.layeredHighlightVisibility(glm::ivec2(x + k, y), glm::ivec2(l.x, l.y),
                                                         l.coc, out.near_coc.row(y)[x + k]);
          const V seen = hn::Load(d, lane_wt);
          nr = hn::Add(nr, hn::Mul(seen, hn::Set(d, l.r)));
          ng = hn::Add(ng, hn::Mul(seen, hn::Set(d, l.g)));
          nb = hn::Add(nb, hn::Mul(seen, hn::Set(d, l.b)));
          wt = hn::IfThenZeroElse(covered, wt);
        }
        if (!far) {
          nr = hn::Add(nr, hn::Mul(wt, hn::Set(d, l.r)));
          ng = hn::Add(ng, hn::Mul(wt, hn::Set(d, l.g)));
          nb = hn::Add(nb, hn::Mul(wt, hn::Set(d, l.b)));
        } else {
          fr = hn::Add(fr, hn::Mul(wt, hn::Set(d, l.r)));
          fg = hn::Add(fg, hn::Mul(wt, hn::Set(d, l.g)));
          fb = hn::Add(fb, hn::Mul(wt, hn::Set(d, l.b)));
        }
      }
      // Pointers, not an array of vectors: SVE's sizeless vectors cannot be array elements.
      const V* near_add[3] = {&nr, &ng, &nb};
      const V* far_add[3] = {&fr, &fg, &fb};
      for (int ch = 0; ch < 3; ++ch) {
        float* np = out.near_rgb.c[ch].row(y) + x;
        float* fp = out.far_rgb.c[ch].row(y) + x;
        hn::StoreU(hn::Add(hn::LoadU(d, np), *near_add[ch]), d, np);
        hn::StoreU(hn::Add(hn::LoadU(d, fp), *far_add[ch]), d, fp);
      }
    }
  }
}

// Mirrors layered_highlights.glsl's layeredLuminance, Lanes(d) texels from (x, y) on.
template <class D>
HWY_INLINE hn::Vec<D> Luminance(D d, const ConstRgbView& half, int x, int y) {
  return hn::Add(hn::Add(hn::Mul(hn::Set(d, 0.2126f), hn::LoadU(d, half.c[0].row(y) + x)),
                         hn::Mul(hn::Set(d, 0.7152f), hn::LoadU(d, half.c[1].row(y) + x))),
                 hn::Mul(hn::Set(d, 0.0722f), hn::LoadU(d, half.c[2].row(y) + x)));
}

// layered.cpp's highlight_rows with a vector test first: a texel can be a highlight only when
// its CoC is the near layer's least or more and its luminance, a weighted mean of its channels
// (so no more than the largest), above kLayeredHighlightMin, and (where its ring lies on the
// image) at least half its ring darker than a quarter of it, the shader's test before its
// median. The tests are looser than the shader's by a margin, so rounding never drops a
// texel, and the lanes they pass go through the reference's own function: the same
// highlights, to the bit.
void HighlightRows(const LayeredTables& t, const CocParams& lens, const ConstRgbView& full,
                   const ConstRgbView& half, ConstImageView half_coc, ConstImageView share,
                   LayeredHighlights& h, int y0, int y1) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = half_coc.width;
  glsl::LayeredHighlightShader s = ref::layered_highlight_shader(t, lens, full, half, half_coc);
  const V min_coc = hn::Set(d, glsl::kLayeredNearMinCoc * (1.0f - 1e-4f));
  const V min_lum = hn::Set(d, s.kLayeredHighlightMin * (1.0f - 1e-4f));
  const int height = half_coc.height, ring = s.kLayeredHighlightRing;
  const V ratio = hn::Set(d, s.kLayeredHighlightRatio), slack = hn::Set(d, 1e-4f);
  const V one = hn::Set(d, 1.0f), ring_size = hn::Set(d, static_cast<float>(8 * ring));
  for (int y = y0; y < y1; ++y) {
    std::vector<LayeredHighlight>& row = h.rows[static_cast<std::size_t>(y)];
    row.clear();
    int x = 0;
    for (; x + n <= w; x += n) {
      const V brightest =
          hn::Max(hn::Max(hn::LoadU(d, half.c[0].row(y) + x), hn::LoadU(d, half.c[1].row(y) + x)),
                  hn::LoadU(d, half.c[2].row(y) + x));
      auto maybe = hn::And(hn::Ge(hn::Abs(hn::LoadU(d, half_coc.row(y) + x)), min_coc),
                           hn::Gt(brightest, min_lum));
      if (hn::AllFalse(d, maybe)) continue;
      if (x >= ring && x + n + ring <= w && y >= ring && y + ring < height) {
        // The whole ring on the image: a lane is a highlight only if at least half its ring is
        // darker than a quarter of its luminance. Counted against a level a little above the
        // shader's, so the count is never short and no highlight is dropped.
        const V quarter = hn::Div(Luminance(d, half, x, y), ratio);
        const V level = hn::Add(quarter, hn::Mul(hn::Abs(quarter), slack));
        V darker = hn::Zero(d);
        for (int dy = -ring; dy <= ring; ++dy)
          for (int dx = -ring; dx <= ring; ++dx) {
            if (std::abs(dx) < ring && std::abs(dy) < ring) continue;
            darker = hn::Add(
                darker, hn::IfThenElseZero(hn::Lt(Luminance(d, half, x + dx, y + dy), level), one));
          }
        maybe = hn::And(maybe, hn::Ge(hn::Add(darker, darker), ring_size));
        if (hn::AllFalse(d, maybe)) continue;
      }
      HWY_ALIGN std::int32_t lanes[2 * kLayeredTileHalf * 4];
      hn::Store(hn::VecFromMask(hn::RebindToSigned<decltype(d)>(),
                                hn::RebindMask(hn::RebindToSigned<decltype(d)>(), maybe)),
                hn::RebindToSigned<decltype(d)>(), lanes);
      for (int i = 0; i < n; ++i)
        if (lanes[i] != 0) ref::layered_highlight(s, half_coc, share, row, x + i, y);
    }
    for (; x < w; ++x) ref::layered_highlight(s, half_coc, share, row, x, y);
  }
}

// layered_dilate.glsl a vector of tiles at a time: every neighbour's radius and gap as the
// shader computes them, lanes whose neighbour is off the tile grid left out; max is exact, so
// the result is the shader's to the bit.
void DilateRows(ConstImageView tile_min, ConstImageView tile_max, int tile_radius, ImageView reach,
                int y0, int y1) {
  const hn::CappedTag<float, 2 * kLayeredTileHalf> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int tw = tile_min.width, th = tile_min.height;
  const V half = hn::Set(d, 0.5f);
  for (int ty = y0; ty < y1; ++ty)
    for (int tx = 0; tx < tw; tx += n) {
      V best = hn::Zero(d);
      for (int dy = -tile_radius; dy <= tile_radius; ++dy) {
        const int qy = ty + dy;
        if (qy < 0 || qy >= th) continue;
        for (int dx = -tile_radius; dx <= tile_radius; ++dx) {
          const int qx = tx + dx;
          const auto on = LanesOnImage(d, qx, tw);
          const V lo_v = LoadClipped(d, tile_min, qx, qy), hi_v = LoadClipped(d, tile_max, qx, qy);
          const V r = hn::Mul(half, hn::Max(hn::Neg(lo_v), hi_v));
          const float gx = std::max(static_cast<float>(std::abs(dx)) - 1.0f, 0.0f) *
                           static_cast<float>(glsl::kLayeredTile);
          const float gy = std::max(static_cast<float>(std::abs(dy)) - 1.0f, 0.0f) *
                           static_cast<float>(glsl::kLayeredTile);
          const auto reaches = hn::And(on, hn::Le(hn::Set(d, gx * gx + gy * gy), hn::Mul(r, r)));
          best = hn::IfThenElse(reaches, hn::Max(best, r), best);
        }
      }
      HWY_ALIGN float out[2 * kLayeredTileHalf];
      hn::Store(best, d, out);
      for (int k = 0; k < n && tx + k < tw; ++k) reach.row(ty)[tx + k] = out[k];
    }
}

const LayeredKernels kLayeredTable{DownsampleRows, TilesRows, DilateRows,   GatherRows,
                                   HighlightRows,  SplatRows, CompositeRows};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "simd/targets.h"
namespace postfx {

const LayeredKernels* layered_simd_kernels(std::int64_t target) {
  return pick_simd_table<LayeredKernels>(target, POSTFX_SIMD_TABLES(kLayeredTable));
}

}  // namespace postfx
#endif  // HWY_ONCE
