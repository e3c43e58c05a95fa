// Image metrics for judging depth of field against the thin-lens ground truth: PSNR on
// linear HDR and on tone-mapped sRGB, SSIM, each over the whole image or a region mask; the
// regions where the seed's methods fail (the halo band behind sharp silhouettes, the near-edge
// band where blurry foreground crosses a sharp background); the shape of bokeh highlights;
// and temporal flicker.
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

// The same SSIM for many images against one reference: the reference's luma and its windowed
// moments are computed once, and one map of every pixel's SSIM serves every region's mean.
// The window is separable (its weights and the clamp at the border are per axis), so it is
// filtered as rows then columns.
class SsimReference {
 public:
  explicit SsimReference(const postfx::ConstRgbView& reference);
  // Every pixel's SSIM of test against the reference (row-major, width * height).
  std::vector<double> map(const postfx::ConstRgbView& test) const;

 private:
  int width_, height_;
  std::vector<double> luma_, mean_, square_mean_;  // the reference's luma, E[b], E[b^2]
};
// The mean of an SSIM map over the region's pixels (NaN for an empty region).
double mean_over(const std::vector<double>& map, const Mask& region);

// The halo band: background pixels (depth at least `gap` times an in-focus neighbour's)
// within `radius` pixels of an in-focus pixel (|CoC| <= 1 px). Where a sharp subject's
// colour bleeds onto the blurred background behind it.
Mask halo_band(postfx::ConstImageView depth, postfx::ConstImageView coc, int radius,
               float gap = 1.5f);

// The near-edge band: in-focus pixels (|CoC| <= 1) at least `gap` times deeper than a blurry
// foreground pixel (CoC <= -min_coc) whose blur radius (|CoC| / 2) reaches them. The ground
// truth spreads the foreground over them; a gather that keeps in-focus pixels sharp leaves a
// hard near edge there.
Mask near_edge_band(postfx::ConstImageView depth, postfx::ConstImageView coc, float min_coc = 3.0f,
                    float gap = 1.5f);

// A bright point light in the sharp frame, where its bokeh disc should be.
struct Highlight {
  float x = 0, y = 0;     // centre, pixels (the luminance centroid in the sharp frame)
  float diameter_px = 0;  // the thin-lens CoC at its depth
};
// Isolated highlights: connected pixels of the sharp frame brighter than min_luminance (linear)
// whose ideal disc (diameter from the CoC, at least min_diameter_px) lies inside the image and
// overlaps no other highlight's disc, margin included. Sorted by position (y, then x).
std::vector<Highlight> find_highlights(const postfx::ConstRgbView& sharp,
                                       postfx::ConstImageView coc, float min_luminance = 4.0f,
                                       float min_diameter_px = 8.0f);

// Radial mean of a highlight's above-background luminance in `bins` rings from the centre to
// 1.5 radii, divided by its mean over the inner half radius (so 1 inside an ideal disc, 0 out).
std::vector<double> radial_profile(const postfx::ConstRgbView& image, const Highlight& h,
                                   int bins = 24);

// How a highlight's bokeh compares with the ideal disc of its diameter:
struct BokehShape {
  double iou = 0;         // area overlap of the pixels above half the plateau, with the disc
  double asymmetry = 0;   // RMS over 8 sectors about the centre of the mean energy less the
                          // reference's scaled to the same total (a round disc's equal sectors
                          // without one), over the mean: std / mean for a round disc
  double ripple = 0;      // RMS of the radial profile about 1 over radii 0.1..0.8 (rings)
  double edge_error = 0;  // RMS of the radial profile minus the reference's over 0.6..1.4
};
// `reference_profile` is radial_profile() of the ground truth (empty: edge_error against the
// ideal step at radius 1), `reference_sectors` its sector_means() (empty: a round disc's equal
// sectors). Against the truth's sectors a polygon is not counted lopsided for its own shape: a
// perfect pentagon's 8 sectors alone spread by 0.054.
BokehShape bokeh_shape(const postfx::ConstRgbView& image, const Highlight& h,
                       const std::vector<double>& reference_profile = {},
                       const std::vector<double>& reference_sectors = {});

// A highlight's mean above-background luminance per pixel in 8 sectors of 45 degrees about its
// centre, out to 1.2 radii (sector 0 starts at -180 degrees, image y down).
std::vector<double> sector_means(const postfx::ConstRgbView& image, const Highlight& h);

// A highlight's disc against the ground truth's, each above its own background (as
// bokeh_shape measures it): the energy within 1.3 radii over the truth's (1: energy-true), and
// the IoU of the pixels above half their plateaus (the truth's disc has the aperture's shape).
struct HighlightMatch {
  double energy_ratio = 0;
  double iou = 0;
};
HighlightMatch match_highlight(const postfx::ConstRgbView& image, const postfx::ConstRgbView& truth,
                               const Highlight& h);

// Temporal flicker: the RMS over frames and pixels of the frame-to-frame change of the tone-mapped
// sRGB output minus that of the ground truth, ((m[t+1] - m[t]) - (g[t+1] - g[t])), in units of
// 1/255. Zero when a method moves exactly as the truth does; quarter-res shimmer raises it.
double flicker(const std::vector<postfx::ConstRgbView>& method,
               const std::vector<postfx::ConstRgbView>& truth);

}  // namespace eval
