// encode_rgba8_row per SIMD target: the same clamp and table index as encode_srgb8, the
// table read by a gather; the row's tail shorter than a vector goes through encode_srgb8.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/display_encode.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <cmath>

#include "base/srgb.h"
#include "game/display_encode.h"

HWY_BEFORE_NAMESPACE();
namespace game {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void EncodeRgba8Row(const float* r, const float* g, const float* b, int n, float scale,
                    std::uint8_t* out) {
  const std::uint32_t* lut = display_lut().data();
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const auto vscale = hn::Set(df, scale), zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const auto steps = hn::Set(df, static_cast<float>(kDisplayLutSize)), half = hn::Set(df, 0.5f);
  const auto alpha = hn::Set(du, 0xFF000000u);
  // The index truncates as encode_srgb8's cast does (c * steps is exact: a power of two).
  // Gt is false for NaN, which so becomes 0 as in encode_srgb8.
  const auto code = [&](const float* p, int x) {
    const auto s = hn::Mul(hn::LoadU(df, p + x), vscale);
    const auto c = hn::IfThenElse(hn::Gt(s, zero), hn::Min(s, one), zero);
    const auto index = hn::ConvertTo(di, hn::Add(hn::Mul(c, steps), half));
    return hn::BitCast(du, hn::GatherIndex(di, reinterpret_cast<const std::int32_t*>(lut), index));
  };
  int x = 0;
  for (; x + lanes <= n; x += lanes) {
    const auto px = hn::Or(hn::Or(code(r, x), hn::ShiftLeft<8>(code(g, x))),
                           hn::Or(hn::ShiftLeft<16>(code(b, x)), alpha));
    hn::StoreU(px, du, reinterpret_cast<std::uint32_t*>(out + 4 * x));
  }
  for (; x < n; ++x) {
    out[4 * x + 0] = encode_srgb8(lut, r[x], scale);
    out[4 * x + 1] = encode_srgb8(lut, g[x], scale);
    out[4 * x + 2] = encode_srgb8(lut, b[x], scale);
    out[4 * x + 3] = 255;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace game
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace game {

const std::array<std::uint32_t, kDisplayLutSize + 1>& display_lut() {
  static const auto lut = [] {
    std::array<std::uint32_t, kDisplayLutSize + 1> t{};
    for (int i = 0; i <= kDisplayLutSize; ++i) {
      const double v = static_cast<double>(i) / kDisplayLutSize;
      t[static_cast<std::size_t>(i)] =
          static_cast<std::uint32_t>(std::lround(base::linear_to_srgb(v) * 255.0));
    }
    return t;
  }();
  return lut;
}

HWY_EXPORT(EncodeRgba8Row);

void encode_rgba8_row(const float* r, const float* g, const float* b, int n, float scale,
                      std::uint8_t* out) {
  HWY_DYNAMIC_DISPATCH(EncodeRgba8Row)(r, g, b, n, scale, out);
}

}  // namespace game
#endif  // HWY_ONCE
