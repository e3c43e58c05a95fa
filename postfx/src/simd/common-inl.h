// The SIMD twins of shaders/common.glsl's functions, one vector of pixels at a time. Each
// mirrors common.glsl's function of the same name operation for operation, so a SIMD pass
// gives the scalar reference's result to the last bit; change both together. Arithmetic is
// spelled hn::Add, hn::Mul and so on, never + or *: SVE's vectors are sizeless types, which
// have no operators (nor can they be members of a struct or elements of an array).
#if defined(POSTFX_SIMD_COMMON_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef POSTFX_SIMD_COMMON_INL_H_
#undef POSTFX_SIMD_COMMON_INL_H_
#else
#define POSTFX_SIMD_COMMON_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;

// Mirrors common.glsl's sanitizeColor.
HWY_INLINE V SanitizeColor(V v) {
  const D d;
  const V m = hn::Set(d, 65504.0f);  // common.glsl's kMaxColor
  return hn::IfThenZeroElse(hn::IsNaN(v), hn::Min(hn::Max(v, hn::Neg(m)), m));
}

// Mirrors common.glsl's cocThinLensPx.
HWY_INLINE V CocThinLensPx(V depth_m, V scale_px, V focus_m, V max_coc_px) {
  const D d;
  const V c = hn::Mul(scale_px, hn::Sub(hn::Set(d, 1.0f), hn::Div(focus_m, depth_m)));
  return hn::Min(hn::Max(c, hn::Neg(max_coc_px)), max_coc_px);
}

// Mirrors common.glsl's cocFocalRangePx.
HWY_INLINE V CocFocalRangePx(V depth_m, V focus_m, V focal_range_m, V max_coc_px) {
  const D d;
  const V blur =
      hn::Min(hn::Div(hn::Abs(hn::Sub(depth_m, focus_m)), focal_range_m), hn::Set(d, 1.0f));
  return hn::Mul(hn::IfThenElse(hn::Lt(depth_m, focus_m), hn::Neg(blur), blur), max_coc_px);
}

// Mirrors common.glsl's dofBlendFactor.
HWY_INLINE V DofBlendFactor(V coc_px) {
  const D d;
  const V one = hn::Set(d, 1.0f);
  return hn::Min(hn::Max(hn::Mul(hn::Sub(hn::Abs(coc_px), one), hn::Set(d, 0.5f)), hn::Zero(d)),
                 one);
}

// Mirrors common.glsl's cocRadiusQuarterRes.
HWY_INLINE V CocRadiusQuarterRes(V coc_px) {
  const D d;
  return hn::Mul(hn::Abs(coc_px), hn::Set(d, 0.25f));
}

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#endif  // POSTFX_SIMD_COMMON_INL_H_
