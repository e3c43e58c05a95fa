#include "texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "base/srgb.h"

namespace engine {

MipTexture::MipTexture(const Image& image, const Sampler& sampler) : sampler_(sampler) {
  if (image.width <= 0 || image.height <= 0) return;
  std::array<float, 256> decode{};
  for (int i = 0; i < 256; ++i)
    decode[static_cast<std::size_t>(i)] = base::srgb_to_linear(i / 255.0f);

  // Level sizes first, so every level lives in one array.
  std::vector<std::pair<int, int>> sizes = {{image.width, image.height}};
  while (sampler_.mipmaps && (sizes.back().first > 1 || sizes.back().second > 1))
    sizes.emplace_back(std::max(1, sizes.back().first / 2), std::max(1, sizes.back().second / 2));
  // The float levels row-major (for filtering), the stored ones in 4x4 blocks.
  std::size_t total = 0, blocked_total = 0;
  std::vector<std::size_t> float_offset;
  for (const auto& [w, h] : sizes) {
    float_offset.push_back(total);
    level_offset_.push_back(static_cast<std::int32_t>(blocked_total));
    level_width_.push_back(w);
    level_height_.push_back(h);
    level_block_row_.push_back(texture_detail::block_row_texels(w));
    total += static_cast<std::size_t>(w) * h;
    blocked_total += static_cast<std::size_t>(level_block_row_.back()) * ((h + 3) / 4);
  }
  // Filter in float, then store as colour words and 16-bit alpha.
  std::vector<glm::vec4> texels(total);
  struct FloatLevel {
    int width, height;
    const glm::vec4* texels;
  };
  std::vector<FloatLevel> float_levels;
  for (std::size_t l = 0; l < sizes.size(); ++l)
    float_levels.push_back({sizes[l].first, sizes[l].second, texels.data() + float_offset[l]});

  glm::vec4* base = texels.data();
  for (std::size_t i = 0; i < static_cast<std::size_t>(image.width) * image.height; ++i) {
    const std::uint8_t* p = &image.rgba[i * 4];
    base[i] = {decode[p[0]], decode[p[1]], decode[p[2]], p[3] / 255.0f};
  }
  // Box filter; an odd edge folds its last texel into the last output texel's footprint.
  for (std::size_t l = 1; l < float_levels.size(); ++l) {
    const FloatLevel& src = float_levels[l - 1];
    const FloatLevel& dst = float_levels[l];
    glm::vec4* out = texels.data() + float_offset[l];
    for (int y = 0; y < dst.height; ++y) {
      const int y0 = std::min(2 * y, src.height - 1);
      const int y1 = std::min(2 * y + 1, src.height - 1);
      for (int x = 0; x < dst.width; ++x) {
        const int x0 = std::min(2 * x, src.width - 1);
        const int x1 = std::min(2 * x + 1, src.width - 1);
        const auto at = [&](int xx, int yy) {
          return src.texels[static_cast<std::ptrdiff_t>(yy) * src.width + xx];
        };
        out[static_cast<std::ptrdiff_t>(y) * dst.width + x] =
            0.25f * (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1));
      }
    }
  }
  // Block padding (levels narrower or shorter than 4) stays zero and is never read.
  colour_.assign(blocked_total, 0u);
  alpha_.assign(blocked_total, 0u);
  for (std::size_t l = 0; l < sizes.size(); ++l) {
    const auto [w, h] = sizes[l];
    const std::size_t first = static_cast<std::size_t>(level_offset_[l]);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const glm::vec4& t = float_levels[l].texels[static_cast<std::ptrdiff_t>(y) * w + x];
        const std::size_t i = first + static_cast<std::size_t>(
                                          texture_detail::blocked_index(x, y, level_block_row_[l]));
        colour_[i] = texture_detail::encode_colour(glm::vec3(t));
        alpha_[i] = static_cast<std::uint32_t>(std::lround(std::clamp(t.a, 0.0f, 1.0f) * 65535.0f));
      }
    levels_.push_back({w, h, level_block_row_[l], colour_.data() + first, alpha_.data() + first});
  }
  for (auto* table : {&level_offset_, &level_width_, &level_height_, &level_block_row_})
    table->resize(std::max<std::size_t>(table->size(), kLevelTableSize), table->back());
  const auto power_of_two = [](int n) { return (n & (n - 1)) == 0; };
  gather_ready_ = sampler_.wrap_s == Wrap::Repeat && sampler_.wrap_t == Wrap::Repeat &&
                  sampler_.mag_linear && sampler_.min_linear && power_of_two(image.width) &&
                  power_of_two(image.height) && blocked_total < (std::size_t{1} << 29) &&
                  sizes.size() <= static_cast<std::size_t>(kLevelTableSize);
}

}  // namespace engine
