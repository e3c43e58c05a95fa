#include "texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace engine {

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

MipTexture::MipTexture(const Image& image, const Sampler& sampler) : sampler_(sampler) {
  if (image.width <= 0 || image.height <= 0) return;
  std::array<float, 256> decode{};
  for (int i = 0; i < 256; ++i) decode[static_cast<std::size_t>(i)] = srgb_to_linear(i / 255.0f);

  Level base;
  base.width = image.width;
  base.height = image.height;
  base.texels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (std::size_t i = 0; i < base.texels.size(); ++i) {
    const std::uint8_t* p = &image.rgba[i * 4];
    base.texels[i] = {decode[p[0]], decode[p[1]], decode[p[2]], p[3] / 255.0f};
  }
  levels_.push_back(std::move(base));
  // Box filter; an odd edge folds its last texel into the last output texel's footprint.
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& src = levels_.back();
    Level dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.texels.resize(static_cast<std::size_t>(dst.width) * dst.height);
    for (int y = 0; y < dst.height; ++y) {
      const int y0 = std::min(2 * y, src.height - 1);
      const int y1 = std::min(2 * y + 1, src.height - 1);
      for (int x = 0; x < dst.width; ++x) {
        const int x0 = std::min(2 * x, src.width - 1);
        const int x1 = std::min(2 * x + 1, src.width - 1);
        const auto at = [&](int xx, int yy) {
          return src.texels[static_cast<std::size_t>(yy) * src.width + xx];
        };
        dst.texels[static_cast<std::size_t>(y) * dst.width + x] =
            0.25f * (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1));
      }
    }
    levels_.push_back(std::move(dst));
    if (!sampler_.mipmaps) break;  // one level is all a non-mipmapped sampler reads
  }
  if (!sampler_.mipmaps) levels_.resize(1);
}

}  // namespace engine
