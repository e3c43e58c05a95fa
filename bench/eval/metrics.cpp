#include "metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eval {
namespace {

float srgb_encode(float v) {
  v = std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

double psnr_from(double sum_sq, std::size_t n, double peak) {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mse = sum_sq / static_cast<double>(n);
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

// Rec. 709 luma of the tone-mapped sRGB image, as a dense width * height array.
std::vector<double> luma(const postfx::ConstRgbView& img) {
  const int w = img.width(), h = img.height();
  std::vector<double> out(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out[static_cast<std::size_t>(y) * w + x] = 0.2126 * srgb_encode(img.c[0].at(x, y)) +
                                                 0.7152 * srgb_encode(img.c[1].at(x, y)) +
                                                 0.0722 * srgb_encode(img.c[2].at(x, y));
  return out;
}

}  // namespace

std::size_t Mask::count() const {
  return static_cast<std::size_t>(
      std::count_if(in.begin(), in.end(), [](std::uint8_t v) { return v != 0; }));
}

Mask everything(int width, int height) {
  return {width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 1)};
}

double psnr_linear(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
                   const Mask& region) {
  double sum_sq = 0, peak = 0;
  std::size_t n = 0;
  for (int y = 0; y < reference.height(); ++y)
    for (int x = 0; x < reference.width(); ++x) {
      if (!region.at(x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double r = reference.c[c].at(x, y), d = test.c[c].at(x, y) - r;
        sum_sq += d * d;
        peak = std::max(peak, r);
        ++n;
      }
    }
  return psnr_from(sum_sq, n, peak > 0 ? peak : 1.0);
}

double psnr_srgb(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
                 const Mask& region) {
  double sum_sq = 0;
  std::size_t n = 0;
  for (int y = 0; y < reference.height(); ++y)
    for (int x = 0; x < reference.width(); ++x) {
      if (!region.at(x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = srgb_encode(test.c[c].at(x, y)) - srgb_encode(reference.c[c].at(x, y));
        sum_sq += d * d;
        ++n;
      }
    }
  return psnr_from(sum_sq, n, 1.0);
}

double ssim(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
            const Mask& region) {
  const int w = reference.width(), h = reference.height();
  const std::vector<double> a = luma(test), b = luma(reference);
  constexpr int kRadius = 5;
  double weights[2 * kRadius + 1];
  double total = 0;
  for (int i = -kRadius; i <= kRadius; ++i)
    total += weights[i + kRadius] = std::exp(-i * i / (2 * 1.5 * 1.5));
  for (double& wt : weights) wt /= total;
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!region.at(x, y)) continue;
      double ma = 0, mb = 0, saa = 0, sbb = 0, sab = 0;
      for (int dy = -kRadius; dy <= kRadius; ++dy)
        for (int dx = -kRadius; dx <= kRadius; ++dx) {
          const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
          const double wt = weights[dx + kRadius] * weights[dy + kRadius];
          const double va = a[static_cast<std::size_t>(yy) * w + xx];
          const double vb = b[static_cast<std::size_t>(yy) * w + xx];
          ma += wt * va;
          mb += wt * vb;
          saa += wt * va * va;
          sbb += wt * vb * vb;
          sab += wt * va * vb;
        }
      const double va = saa - ma * ma, vb = sbb - mb * mb, cov = sab - ma * mb;
      sum += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

Mask halo_band(postfx::ConstImageView depth, postfx::ConstImageView coc, int radius, float gap) {
  const int w = depth.width, h = depth.height;
  Mask band{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!(std::abs(coc.at(x, y)) <= 1.0f)) continue;  // in focus
      const float d = depth.at(x, y);
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h || dx * dx + dy * dy > radius * radius)
            continue;
          if (depth.at(xx, yy) >= gap * d) band.in[static_cast<std::size_t>(yy) * w + xx] = 1;
        }
    }
  return band;
}

}  // namespace eval
