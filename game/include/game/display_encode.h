// Linear HDR rows to the display's 8-bit sRGB RGBA: the tone map every frame ends with.
// One table (the sRGB curve sampled at kDisplayLutSize + 1 points) serves the scalar
// reference and the SIMD rows alike, so both give the same bytes.
#pragma once

#include <array>
#include <cstdint>

namespace game {

// 4096 steps keep the darkest codes within one level of the exact curve.
inline constexpr int kDisplayLutSize = 4096;

// The table, widened to 32 bits so SIMD targets can gather from it.
const std::array<std::uint32_t, kDisplayLutSize + 1>& display_lut();

// One channel: v * scale clamped to [0, 1] (NaN to 0), rounded to the nearest table step.
inline std::uint8_t encode_srgb8(const std::uint32_t* lut, float v, float scale) {
  const float s = v * scale;
  const float c = s > 0.0f ? (s < 1.0f ? s : 1.0f) : 0.0f;
  return static_cast<std::uint8_t>(lut[static_cast<int>(c * kDisplayLutSize + 0.5f)]);
}

// n pixels of planar r, g, b to interleaved RGBA (alpha 255) at out, through the best SIMD
// target this CPU runs (Highway's dynamic dispatch); byte for byte encode_srgb8's result.
void encode_rgba8_row(const float* r, const float* g, const float* b, int n, float scale,
                      std::uint8_t* out);

}  // namespace game
