// The set-up's vertex transform, vectorised with Highway and compiled once per target: a
// vertex a lane, to clip space, its outcode and its snapped screen position. Each operation is
// the scalar code's, in its order and without fused multiply-adds, so every target gives the
// scalar snap's numbers to the bit.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vertex_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "raster.h"

HWY_BEFORE_NAMESPACE();
namespace engine::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// (a.x p.x + a.y p.y) + a.z p.z + offset, as glm::dot and the addition round it.
HWY_INLINE VF Row(const glm::vec3& a, float offset, VF px, VF py, VF pz) {
  const DF df;
  const VF sum = hn::Add(hn::Add(hn::Mul(hn::Set(df, a.x), px), hn::Mul(hn::Set(df, a.y), py)),
                         hn::Mul(hn::Set(df, a.z), pz));
  return hn::Add(sum, hn::Set(df, offset));
}

// renderer.cpp's round_half_away: truncation, then a step away from zero for halves and
// beyond (|x| <= 2^21 here, so int32 and the float difference are exact).
HWY_INLINE VI RoundHalfAway(VF x) {
  const DF df;
  const DI di;
  const VI i = hn::ConvertTo(di, x);  // truncates
  const VF frac = hn::Sub(x, hn::ConvertTo(df, i));
  const VI up =
      hn::IfThenElseZero(hn::RebindMask(di, hn::Ge(frac, hn::Set(df, 0.5f))), hn::Set(di, 1));
  const VI down =
      hn::IfThenElseZero(hn::RebindMask(di, hn::Le(frac, hn::Set(df, -0.5f))), hn::Set(di, 1));
  return hn::Sub(hn::Add(i, up), down);
}

HWY_INLINE VI Bit(hn::Mask<DF> m, std::uint16_t bit) {
  const DI di;
  return hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, bit));
}

void TransformVertices(const VertexTransformJob& job) {
  const DF df;
  const DI di;
  const hn::Rebind<std::uint16_t, DI> du16;
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df_of_dd;
  const std::size_t lanes = hn::Lanes(df);
  const FrameGeometry& g = job.geometry;
  const bool far_finite = std::isfinite(g.zfar);
  const VF znear = hn::Set(df, g.znear), zfar = hn::Set(df, g.zfar);
  const VF guard_x = hn::Set(df, g.guard_x), guard_y = hn::Set(df, g.guard_y);
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const VF half_w = hn::Set(df, 0.5f * static_cast<float>(g.width));
  const VF half_h = hn::Set(df, 0.5f * static_cast<float>(g.height));
  const VF subpixel = hn::Set(df, static_cast<float>(kSubpixel));
  constexpr float kLimit = kGuardBandPixels * kSubpixel;
  const VF limit = hn::Set(df, kLimit), neg_limit = hn::Set(df, -kLimit);
  const float* positions = reinterpret_cast<const float*>(job.positions);
  alignas(64) float tail[3 * hn::MaxLanes(df)] = {};
  for (std::size_t v = 0; v < job.count; v += lanes) {
    const std::size_t n = std::min(lanes, job.count - v);
    const float* xyz = positions + 3 * v;
    if (n < lanes) {  // the last vertices, padded with zeros (their lanes are not stored)
      std::copy(xyz, xyz + 3 * n, tail);
      xyz = tail;
    }
    VF px, py, pz;
    hn::LoadInterleaved3(df, xyz, px, py, pz);
    const VF x = Row(g.row_x, g.off_x, px, py, pz);
    const VF y = Row(g.row_y, g.off_y, px, py, pz);
    const VF w = Row(g.row_w, g.off_w, px, py, pz);
    const auto finite = hn::And(hn::And(hn::IsFinite(x), hn::IsFinite(y)), hn::IsFinite(w));
    const auto usable = hn::And(finite, hn::Ge(hn::Sub(w, znear), zero));
    VI code = hn::Or(hn::Or(Bit(hn::Gt(x, w), kOutRight), Bit(hn::Lt(x, hn::Neg(w)), kOutLeft)),
                     hn::Or(Bit(hn::Gt(y, w), kOutTop), Bit(hn::Lt(y, hn::Neg(w)), kOutBottom)));
    code = hn::Or(code, Bit(hn::Lt(w, znear), kOutNear));
    code = hn::Or(code, Bit(hn::Lt(hn::Sub(w, znear), zero), kClipNear));
    if (far_finite) {
      code = hn::Or(code, Bit(hn::Gt(w, zfar), kOutFar));
      code = hn::Or(code, Bit(hn::Lt(hn::Sub(zfar, w), zero), kClipFar));
    }
    code = hn::Or(code, Bit(hn::Lt(hn::Add(x, hn::Mul(guard_x, w)), zero), kClipLeft));
    code = hn::Or(code, Bit(hn::Lt(hn::Sub(hn::Mul(guard_x, w), x), zero), kClipRight));
    code = hn::Or(code, Bit(hn::Lt(hn::Add(y, hn::Mul(guard_y, w)), zero), kClipBottom));
    code = hn::Or(code, Bit(hn::Lt(hn::Sub(hn::Mul(guard_y, w), y), zero), kClipTop));
    code = hn::IfThenElse(hn::RebindMask(di, finite), code, hn::Set(di, kNotFinite));
    // The snap, where usable (elsewhere w may be zero or not finite: 1 stands in for it).
    const VF safe_w = hn::IfThenElse(usable, w, one);
    const VF inv_w = hn::Div(one, safe_w);
    const VF sx =
        hn::Min(hn::Max(hn::Mul(hn::Mul(hn::Mul(x, inv_w), half_w), subpixel), neg_limit), limit);
    const VF sy =
        hn::Min(hn::Max(hn::Mul(hn::Mul(hn::Mul(y, inv_w), half_h), subpixel), neg_limit), limit);
    const auto usable_i = hn::RebindMask(di, usable);
    const VI snapped_x =
        hn::IfThenElseZero(usable_i, RoundHalfAway(hn::IfThenElseZero(usable, sx)));
    const VI snapped_y =
        hn::IfThenElseZero(usable_i, RoundHalfAway(hn::IfThenElseZero(usable, sy)));
    if (n == lanes) {
      hn::StoreU(x, df, job.clip_x + v);
      hn::StoreU(y, df, job.clip_y + v);
      hn::StoreU(w, df, job.clip_w + v);
      hn::StoreU(snapped_x, di, job.screen_x + v);
      hn::StoreU(snapped_y, di, job.screen_y + v);
      hn::StoreU(hn::DemoteTo(du16, code), du16, job.outcode + v);
    } else {
      const auto first = hn::FirstN(df, n);
      const auto first_i = hn::FirstN(di, n);
      hn::BlendedStore(x, first, df, job.clip_x + v);
      hn::BlendedStore(y, first, df, job.clip_y + v);
      hn::BlendedStore(w, first, df, job.clip_w + v);
      hn::BlendedStore(snapped_x, first_i, di, job.screen_x + v);
      hn::BlendedStore(snapped_y, first_i, di, job.screen_y + v);
      alignas(64) std::uint16_t codes[hn::MaxLanes(di)];
      hn::Store(hn::DemoteTo(du16, code), du16, codes);
      for (std::size_t l = 0; l < n; ++l) job.outcode[v + l] = codes[l];
    }
    // q = 1 / W in double, as the scalar snap divides; 0 where not usable.
    alignas(64) float w_lanes[hn::MaxLanes(df)];
    alignas(64) double q_lanes[hn::MaxLanes(df)];
    hn::Store(hn::IfThenElseZero(usable, w), df, w_lanes);
    for (std::size_t k = 0; k < lanes; k += hn::Lanes(dd)) {
      const auto wd = hn::PromoteTo(dd, hn::Load(df_of_dd, w_lanes + k));
      const auto valid = hn::Ne(wd, hn::Zero(dd));
      const auto one_d = hn::Set(dd, 1.0);
      hn::Store(hn::IfThenElseZero(valid, hn::Div(one_d, hn::IfThenElse(valid, wd, one_d))), dd,
                q_lanes + k);
    }
    for (std::size_t l = 0; l < n; ++l) job.screen_q[v + l] = q_lanes[l];
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace engine::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace engine::detail {
HWY_EXPORT(TransformVertices);

void transform_vertices(const VertexTransformJob& job) {
  HWY_DYNAMIC_DISPATCH(TransformVertices)(job);
}
}  // namespace engine::detail
#endif  // HWY_ONCE
