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

#include <hwy/highway.h>

#include <cmath>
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

// Mirrors layered_common.glsl's layeredReachRadius and layeredSampleWeight.
template <class D>
HWY_INLINE hn::Vec<D> SampleWeight(D d, hn::Vec<D> sample_coc, hn::Vec<D> centre_coc,
                                   hn::Vec<D> centre_radius, float scale, hn::Vec<D> distance,
                                   float area, float spacing, float unit_area) {
  const hn::Vec<D> r = hn::Mul(hn::Abs(sample_coc), hn::Set(d, scale));
  const hn::Vec<D> radius =
      hn::IfThenElse(hn::Gt(sample_coc, centre_coc), hn::Min(r, centre_radius), r);
  const hn::Vec<D> cover = hn::Min(
      hn::Max(
          hn::Add(hn::Mul(hn::Sub(radius, distance), hn::Set(d, 1.0f / std::max(spacing, 1.0f))),
                  hn::Set(d, 0.5f)),
          hn::Zero(d)),
      hn::Set(d, 1.0f));
  const hn::Vec<D> rr = hn::Max(radius, hn::Set(d, 0.5f));
  return hn::Div(hn::Mul(cover, hn::Set(d, area)), hn::Mul(hn::Mul(hn::Set(d, unit_area), rr), rr));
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
  const hn::CappedTag<float, kLayeredTileHalf> d;
  const hn::RebindToSigned<decltype(d)> di;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = half_coc.width, h = half_coc.height;
  const int ring_count = static_cast<int>(t.ring_x.size());
  // The samples' offsets and aperture distances for one reach, kept while the reach repeats.
  struct SampleOffset {
    int x, y;
    float far_distance, near_distance;
  };
  std::vector<SampleOffset> offsets;
  float table_reach = -1.0f, spacing = 1.0f, area = 1.0f;
  bool texels = true;
  int count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < w; x += n) {
      const float r_half = 0.5f * reach.at(x / kLayeredTileHalf, y / kLayeredTileHalf);
      if (r_half < 0.25f || x + n > w) {
        for (int i = x; i < std::min(x + n, w); ++i)
          ref::layered_gather(t, lens, half, half_coc, share, reach, out, i, y);
        continue;
      }
      if (r_half != table_reach) {  // neighbouring tiles mostly share the dilated reach
        table_reach = r_half;
        const int dense = static_cast<int>(std::floor(r_half + 0.5f));
        const int side = 2 * dense + 1;
        texels = side * side <= ring_count;
        count = texels ? side * side : ring_count;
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
        }
      }
      const V centre = hn::LoadU(d, half_coc.row(y) + x);
      const V centre_radius = hn::Mul(hn::Abs(centre), hn::Set(d, 0.25f));
      V nr = hn::Zero(d), ng = nr, nb = nr, nw = nr, fr = nr, fg = nr, fb = nr, fw = nr;
      V hr = nr, hg = nr, hb = nr, hw = nr;
      const V one = hn::Set(d, 1.0f), near_min = hn::Set(d, -glsl::kLayeredNearMinCoc);
      for (const SampleOffset& o : offsets) {
        const int ox = o.x, oy = o.y;
        const int qx = x + ox, qy = y + oy;
        if (qy < 0 || qy >= h) continue;  // off the image for every lane: skipped, as the reference
        // A sample whose lanes straddle the image's left or right edge: the lanes off it load 0
        // and weigh nothing (the reference skips them), so the border needs no scalar pixels.
        const bool straddles = qx < 0 || qx + n > w;
        const auto on_image =
            straddles ? hn::RebindMask(d, hn::And(hn::Gt(hn::Iota(di, qx), hn::Set(di, -1)),
                                                  hn::Gt(hn::Set(di, w), hn::Iota(di, qx))))
                      : hn::FirstN(d, static_cast<std::size_t>(n));
        auto load = [&](ConstImageView plane) {
          if (!straddles) return hn::LoadU(d, plane.row(qy) + qx);
          HWY_ALIGN float lane[kLayeredTileHalf];
          for (int k = 0; k < n; ++k)
            lane[k] = qx + k >= 0 && qx + k < w ? plane.row(qy)[qx + k] : 0.0f;
          return hn::Load(d, lane);
        };
        const V far_dist = hn::Set(d, o.far_distance);
        const V sc = load(half_coc);
        const V dist =
            inverts ? hn::IfThenElse(hn::Lt(sc, hn::Zero(d)), hn::Set(d, o.near_distance), far_dist)
                    : far_dist;
        const V wt = hn::IfThenElseZero(
            on_image, hn::Mul(load(share), SampleWeight(d, sc, centre, centre_radius, 0.25f, dist,
                                                        area, spacing, unit_area)));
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
        fr = hn::Add(fr, hn::Mul(wf, r));
        fg = hn::Add(fg, hn::Mul(wf, g));
        fb = hn::Add(fb, hn::Mul(wf, b));
        fw = hn::Add(fw, wf);
        hr = hn::Add(hr, hn::IfThenElseZero(is_hole, r));
        hg = hn::Add(hg, hn::IfThenElseZero(is_hole, g));
        hb = hn::Add(hb, hn::IfThenElseZero(is_hole, b));
        hw = hn::Add(hw, hn::IfThenElseZero(is_hole, one));
      }
      const V alpha = hn::Min(nw, one);
      const auto has_near = hn::Gt(nw, hn::Zero(d));
      const V k = hn::Div(alpha, nw);
      hn::StoreU(hn::IfThenElseZero(has_near, hn::Mul(nr, k)), d, out.near_rgb.c[0].row(y) + x);
      hn::StoreU(hn::IfThenElseZero(has_near, hn::Mul(ng, k)), d, out.near_rgb.c[1].row(y) + x);
      hn::StoreU(hn::IfThenElseZero(has_near, hn::Mul(nb, k)), d, out.near_rgb.c[2].row(y) + x);
      hn::StoreU(hn::IfThenElseZero(has_near, alpha), d, out.near_alpha.row(y) + x);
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
  }
}

void CompositeRows(const LayeredTables& t, const ConstRgbView& color, ConstImageView coc,
                   ConstImageView reach, const ConstLayeredHalf& layers, const RgbView& out, int y0,
                   int y1) {
  const hn::CappedTag<float, 2 * kLayeredTileHalf> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  const int w = coc.width, h = coc.height;
  glsl::LayeredCompositeShader s{t, color, coc, reach, layers};
  HWY_ALIGN float slight[3][2 * kLayeredTileHalf];
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < w; x += n) {
      const float r_full = reach.at(x / (2 * kLayeredTileHalf), y / (2 * kLayeredTileHalf));
      const int dense =
          static_cast<int>(std::floor(std::min(r_full, glsl::kLayeredSlightMaxRadius) + 0.5f));
      const bool inside =
          x + n <= w && x - dense >= 0 && x + n - 1 + dense < w && y - dense >= 0 && y + dense < h;
      if (!inside) {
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
      const V c = hn::LoadU(d, coc.row(y) + x);
      const V c_radius = hn::Mul(hn::Abs(c), hn::Set(d, 0.5f));
      // The full-res gather of slight blur, for every lane (the lanes that need none ignore it),
      // unless no lane needs it: blurred past kLayeredSlightTo, a pixel takes the far layer alone.
      const bool slight_needed =
          !hn::AllTrue(d, hn::Le(hn::Set(d, glsl::kLayeredSlightTo), hn::Abs(c)));
      V sr = hn::Zero(d), sg = sr, sb = sr, sw = sr, others = sr;
      const V near_min = hn::Set(d, -glsl::kLayeredNearMinCoc);
      const int slight_dense = slight_needed ? dense : -1;
      for (int dy = -slight_dense; dy <= slight_dense; ++dy)
        for (int dx = -slight_dense; dx <= slight_dense; ++dx) {
          const int qx = x + dx, qy = y + dy;
          const V qc = hn::LoadU(d, coc.row(qy) + qx);
          const V dist = hn::Set(d, std::sqrt(static_cast<float>(dx * dx + dy * dy)));
          const V wt = hn::IfThenZeroElse(
              hn::Le(qc, near_min),
              SampleWeight(d, qc, c, c_radius, 0.5f, dist, 1.0f, 1.0f, 3.14159265f));
          sr = hn::Add(sr, hn::Mul(wt, SanitizeColor(d, hn::LoadU(d, color.c[0].row(qy) + qx))));
          sg = hn::Add(sg, hn::Mul(wt, SanitizeColor(d, hn::LoadU(d, color.c[1].row(qy) + qx))));
          sb = hn::Add(sb, hn::Mul(wt, SanitizeColor(d, hn::LoadU(d, color.c[2].row(qy) + qx))));
          sw = hn::Add(sw, wt);
          if (dx != 0 || dy != 0) others = hn::Add(others, wt);
        }
      // Nothing else reaches a lane's pixel: itself, exactly, as the reference.
      const auto has = hn::Gt(others, hn::Zero(d));
      const V* sums[3] = {&sr, &sg, &sb};
      for (int ch = 0; ch < 3; ++ch) {
        const V sharp = SanitizeColor(d, hn::LoadU(d, color.c[ch].row(y) + x));
        hn::Store(hn::IfThenElse(has, hn::Div(*sums[ch], sw), sharp), d, slight[ch]);
      }
      // The layers' upsampling and the blend, per pixel as the reference does them.
      for (int i = 0; i < n; ++i) {
        const glm::ivec2 p(x + i, y);
        const float ci = coc.at(p.x, p.y);
        const float tt = glsl::clamp((std::abs(ci) - glsl::kLayeredSlightFrom) /
                                         (glsl::kLayeredSlightTo - glsl::kLayeredSlightFrom),
                                     0.0f, 1.0f);
        glm::vec3 base =
            tt < 1.0f ? glm::vec3(slight[0][i], slight[1][i], slight[2][i]) : glm::vec3(0.0f);
        if (tt > 0.0f) base = glsl::mix(base, s.layeredUpsampleFar(p, ci), tt);
        const glm::vec4 near = s.layeredUpsampleNear(p);
        glsl::store_rgb(out, p, glm::vec3(near) + (1.0f - near.w) * base);
      }
    }
  }
}

const LayeredKernels kLayeredTable{layered_reference_kernels().downsample,
                                   layered_reference_kernels().tiles,
                                   layered_reference_kernels().dilate,
                                   GatherRows,
                                   layered_reference_kernels().highlights,
                                   layered_reference_kernels().splat,
                                   CompositeRows};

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
