// Image metrics for judging depth of field against the thin-lens ground truth: PSNR on
// linear HDR and on tone-mapped sRGB, SSIM, each over the whole image or a region mask, and
// the regions where the seed's methods fail (the halo band behind sharp silhouettes).
#pragma once

#include <cstdint>
#include <vector>

#include "postfx/image.h"

namespace eval {

// A region: one byte per pixel (row-major, width * height), non-zero = in the region.
struct Mask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> in;
  std::size_t count() const;
  bool at(int x, int y) const { return in[static_cast<std::size_t>(y) * width + x] != 0; }
};
Mask everything(int width, int height);

// 10 log10(peak^2 / MSE) over R, G, B of the region. Linear: values as they are, peak the
// reference's largest value in the region (so HDR highlights count at their energy). sRGB:
// both images clamped to [0, 1], sRGB-encoded, peak 1. +inf when the images are equal.
double psnr_linear(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
                   const Mask& region);
double psnr_srgb(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
                 const Mask& region);

// Mean SSIM (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 0.01, K2 0.03) on the
// luma of the tone-mapped sRGB images, averaged over the region's pixels.
double ssim(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
            const Mask& region);

// The halo band: background pixels (depth at least `gap` times an in-focus neighbour's)
// within `radius` pixels of an in-focus pixel (|CoC| <= 1 px). Where a sharp subject's
// colour bleeds onto the blurred background behind it.
Mask halo_band(postfx::ConstImageView depth, postfx::ConstImageView coc, int radius,
               float gap = 1.5f);

}  // namespace eval
