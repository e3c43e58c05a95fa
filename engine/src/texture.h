// Textures as the renderer samples them: decoded to linear RGBA with a full mip chain,
// sampled with the glTF sampler's wrap and filter modes (trilinear where it asks for mipmaps).
// Colour is one 32-bit word a texel (encode_colour: the square root of each linear channel,
// red and green in 11 bits, blue in 10), so the material pass's gathers read 4 bytes a
// texel; its steps are at most 0.18 (red, green) and 0.36 (blue) of the 8-bit sRGB source's
// own step anywhere in [0, 1]. Alpha (16-bit unorm) is a second array that only the cut-out
// test reads. Each level is stored in 4x4 blocks of texels (blocked_index) so a bilinear
// footprint touches one or two cache lines whichever way the surface runs across the texture.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/glm.hpp>

#include "engine/scene.h"

namespace engine {

class MipTexture {
 public:
  MipTexture() = default;
  // image: sRGB-encoded RGBA8 (alpha linear); decoded to linear and box-filtered down to 1x1.
  MipTexture(const Image& image, const Sampler& sampler);

  bool empty() const { return levels_.empty(); }
  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  int level_count() const { return static_cast<int>(levels_.size()); }

  // uv in texture space (0..1 spans the image once), footprint: the larger of |d(uv)/dx| and
  // |d(uv)/dy| scaled to level-0 texels, i.e. texels per pixel.
  [[gnu::always_inline]] glm::vec4 sample(glm::vec2 uv, float texels_per_pixel) const;

  // What the SIMD G-buffer pass needs to sample with gathers: every level's texels in one
  // colour and one alpha array (level after level, each in 4x4 blocks; a word a texel), and
  // per level its first texel, size and texels per row of blocks. Only textures the gather
  // path handles exactly (repeat wrap, power-of-two sizes, linear filters) offer it; others
  // are sampled one pixel at a time.
  struct GatherView {
    const std::int32_t* colour = nullptr;        // encode_colour's words
    const std::int32_t* alpha = nullptr;         // 16-bit unorm
    const std::int32_t* level_offset = nullptr;  // in texels
    const std::int32_t* level_width = nullptr;
    const std::int32_t* level_height = nullptr;
    const std::int32_t* level_block_row = nullptr;
    int levels = 0;
  };
  // The per-level tables' length (padded with the last level's values), so a vector can load
  // them whole; gather-ready textures have at most this many levels.
  static constexpr int kLevelTableSize = 16;
  bool gather_ready() const { return gather_ready_; }
  GatherView gather_view() const {
    return {reinterpret_cast<const std::int32_t*>(colour_.data()),
            reinterpret_cast<const std::int32_t*>(alpha_.data()),
            level_offset_.data(),
            level_width_.data(),
            level_height_.data(),
            level_block_row_.data(),
            static_cast<int>(levels_.size())};
  }

 private:
  struct Level {
    int width = 0, height = 0;
    int block_row = 0;                      // texels per row of 4x4 blocks
    const std::uint32_t* colour = nullptr;  // into colour_
    const std::uint32_t* alpha = nullptr;   // into alpha_
  };
  [[gnu::always_inline]] glm::vec4 texel(const Level& level, int x, int y) const;
  [[gnu::always_inline]] glm::vec4 bilinear(const Level& level, glm::vec2 uv) const;
  [[gnu::always_inline]] glm::vec4 nearest(const Level& level, glm::vec2 uv) const;
  std::vector<Level> levels_;
  std::vector<std::uint32_t> colour_, alpha_;
  std::vector<std::int32_t> level_offset_, level_width_, level_height_, level_block_row_;
  bool gather_ready_ = false;
  Sampler sampler_;
};

// Sampling is inlined into the renderer's G-buffer loop, which calls it for most pixels.
namespace texture_detail {

inline int wrap_coordinate(int i, int n, Wrap mode) {
  switch (mode) {
    case Wrap::ClampToEdge: return std::clamp(i, 0, n - 1);
    case Wrap::MirroredRepeat: {
      const int period = 2 * n;
      int m = i % period;
      if (m < 0) m += period;
      return m < n ? m : period - 1 - m;
    }
    case Wrap::Repeat:
    default: {
      int m = i % n;
      return m < 0 ? m + n : m;
    }
  }
}

// Without SSE4.1 in the baseline, std::floor is a library call; this is two instructions.
// (Callers keep |v| well inside int range.)
inline int floor_to_int(float v) {
  const int i = static_cast<int>(v);
  return i - (static_cast<float>(i) > v ? 1 : 0);
}

// log2 for level selection: the exponent plus a quadratic fit of log2 on the mantissa's
// [1, 2) (error below 0.01 of a level), several times cheaper than std::log2.
inline float fast_log2(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const float exponent = static_cast<float>(static_cast<int>((bits >> 23) & 255) - 127);
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  return exponent + (-0.34267148f * m + 2.02801444f) * m - 1.68534296f;
}

// Where texel (x, y) of a level lives: 4x4 blocks of 16 texels in row-major order, the
// texels of a block row-major too. block_row: texels per row of blocks (16 x blocks across).
// raster_simd.cpp's BilinearGather computes it for vectors.
inline std::ptrdiff_t blocked_index(int x, int y, int block_row) {
  return static_cast<std::ptrdiff_t>(y >> 2) * block_row + ((x >> 2) << 4) + ((y & 3) << 2) +
         (x & 3);
}
inline int block_row_texels(int width) {
  return 16 * ((width + 3) / 4);
}

inline constexpr float kUnorm16 = 1.0f / 65535.0f;
// A linear colour as one word: sqrt(channel) quantised, red in bits 0-10, green 11-21 and
// blue 22-31; the square root spends the codes where the eye (and sRGB) does, near black.
// decode_colour squares them back; raster_simd.cpp's ColourWord does the same for vectors.
inline constexpr float kColour11 = 2047.0f, kColour10 = 1023.0f;
inline std::uint32_t encode_colour(glm::vec3 linear) {
  const auto code = [](float v, float scale) {
    return static_cast<std::uint32_t>(std::lround(std::sqrt(std::clamp(v, 0.0f, 1.0f)) * scale));
  };
  return code(linear.r, kColour11) | code(linear.g, kColour11) << 11 |
         code(linear.b, kColour10) << 22;
}
inline glm::vec3 decode_colour(std::uint32_t w) {
  const float r = static_cast<float>(w & 2047u) * (1.0f / kColour11);
  const float g = static_cast<float>((w >> 11) & 2047u) * (1.0f / kColour11);
  const float b = static_cast<float>(w >> 22) * (1.0f / kColour10);
  return {r * r, g * g, b * b};
}

}  // namespace texture_detail

[[gnu::always_inline]] inline glm::vec4 MipTexture::nearest(const Level& l, glm::vec2 uv) const {
  const int x = texture_detail::wrap_coordinate(static_cast<int>(std::floor(uv.x * l.width)),
                                                l.width, sampler_.wrap_s);
  const int y = texture_detail::wrap_coordinate(static_cast<int>(std::floor(uv.y * l.height)),
                                                l.height, sampler_.wrap_t);
  return texel(l, x, y);
}

[[gnu::always_inline]] inline glm::vec4 MipTexture::texel(const Level& l, int x, int y) const {
  const std::ptrdiff_t i = texture_detail::blocked_index(x, y, l.block_row);
  return {texture_detail::decode_colour(l.colour[i]),
          static_cast<float>(l.alpha[i]) * texture_detail::kUnorm16};
}

[[gnu::always_inline]] inline glm::vec4 MipTexture::bilinear(const Level& l, glm::vec2 uv) const {
  const float fx = uv.x * static_cast<float>(l.width) - 0.5f;
  const float fy = uv.y * static_cast<float>(l.height) - 0.5f;
  const int x0i = texture_detail::floor_to_int(fx), y0i = texture_detail::floor_to_int(fy);
  const float tx = fx - static_cast<float>(x0i), ty = fy - static_cast<float>(y0i);
  int x0, x1, y0, y1;
  // Repeat on power-of-two sizes (the common case) wraps with a mask, not a division.
  if (sampler_.wrap_s == Wrap::Repeat && (l.width & (l.width - 1)) == 0) {
    x0 = x0i & (l.width - 1);
    x1 = (x0i + 1) & (l.width - 1);
  } else {
    x0 = texture_detail::wrap_coordinate(x0i, l.width, sampler_.wrap_s);
    x1 = texture_detail::wrap_coordinate(x0i + 1, l.width, sampler_.wrap_s);
  }
  if (sampler_.wrap_t == Wrap::Repeat && (l.height & (l.height - 1)) == 0) {
    y0 = y0i & (l.height - 1);
    y1 = (y0i + 1) & (l.height - 1);
  } else {
    y0 = texture_detail::wrap_coordinate(y0i, l.height, sampler_.wrap_t);
    y1 = texture_detail::wrap_coordinate(y0i + 1, l.height, sampler_.wrap_t);
  }
  const glm::vec4 a00 = texel(l, x0, y0), a01 = texel(l, x1, y0);
  const glm::vec4 a10 = texel(l, x0, y1), a11 = texel(l, x1, y1);
  const glm::vec4 top = a00 + tx * (a01 - a00);
  const glm::vec4 bottom = a10 + tx * (a11 - a10);
  return top + ty * (bottom - top);
}

[[gnu::always_inline]] inline glm::vec4 MipTexture::sample(glm::vec2 uv,
                                                           float texels_per_pixel) const {
  if (levels_.empty()) return glm::vec4(1.0f);
  // Guard the integer conversions against absurd coordinates (huge repeats, NaN).
  if (!(std::abs(uv.x) < 1.0e6f) || !(std::abs(uv.y) < 1.0e6f)) uv = glm::vec2(0.0f);
  const float lod = texels_per_pixel > 1.0f ? texture_detail::fast_log2(texels_per_pixel) : 0.0f;
  if (lod <= 0.0f || levels_.size() == 1) {  // magnification, or no mip chain
    const bool linear = lod <= 0.0f ? sampler_.mag_linear : sampler_.min_linear;
    return linear ? bilinear(levels_[0], uv) : nearest(levels_[0], uv);
  }
  const float max_level = static_cast<float>(levels_.size() - 1);
  const float l = std::min(lod, max_level);
  const int l0 = static_cast<int>(l);
  const int l1 = std::min(l0 + 1, static_cast<int>(max_level));
  const float t = l - static_cast<float>(l0);
  const Level& level0 = levels_[static_cast<std::size_t>(l0)];
  const Level& level1 = levels_[static_cast<std::size_t>(l1)];
  if (!sampler_.min_linear) {
    const glm::vec4 a = nearest(level0, uv);
    return a + t * (nearest(level1, uv) - a);
  }
  const glm::vec4 a = bilinear(level0, uv);
  return a + t * (bilinear(level1, uv) - a);
}

}  // namespace engine
