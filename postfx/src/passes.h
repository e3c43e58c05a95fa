// The passes' row kernels, one table per implementation (scalar reference, each SIMD target).
// Every kernel fills rows [y0, y1) of its output; rows never depend on each other's results.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "glsl.h"
#include "postfx/dof.h"
#include "postfx/image.h"

namespace postfx {

inline constexpr int kMaxComponents = 6;
inline constexpr int kMaxTaps = 129;

struct CocParams {
  CocModelKind model;
  float scale_px, focus_m, focal_range_m, max_coc_px;
};

struct GaussParams {
  int taps;
  const float* offsets;  // normalised: -1..1
  const float* weights;
};

struct CircularParams {
  int components, taps;
  const float* offsets;  // normalised: -1..1
  const float* x_re[kMaxComponents];
  const float* x_im[kMaxComponents];
  const float* y_re[kMaxComponents];  // Niemitalo's weight for g_r
  const float* y_im[kMaxComponents];  // and for g_i
};

struct PoissonParams {
  int count;
  const float* px;
  const float* py;
  const float* length;  // |(px, py)|
  bool depth_aware;
};

// Circular x-pass planes: index (component * 3 + channel) * 2 + (0 real, 1 imaginary).
inline int circ_plane(int component, int channel, int part) {
  return (component * 3 + channel) * 2 + part;
}

// The circular x pass's output, in the layout of the implementation that made it: the
// reference keeps 6C planes (circ_plane order); the SIMD targets keep one plane whose rows
// interleave, per block of one vector of pixels, the 6C values of those pixels, so the y
// pass reads one stream per row instead of 6C.
struct CircularTemp {
  std::vector<ImageView> planes;  // reference
  ImageView blocked;              // SIMD: width 6C * (half-res stride)
};

struct PassKernels {
  void (*coc)(const CocParams&, ConstImageView depth, ImageView coc, int y0, int y1);
  void (*downsample)(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                     ImageView half_coc, int y0, int y1);
  void (*poisson)(const PoissonParams&, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int y0, int y1);
  void (*gauss_x)(const GaussParams&, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int y0, int y1);
  void (*gauss_y)(const GaussParams&, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int y0, int y1);
  void (*circ_x)(const CircularParams&, const ConstRgbView& in, ConstImageView coc,
                 const CircularTemp& out, int y0, int y1);
  void (*circ_y)(const CircularParams&, const CircularTemp& in, ConstImageView coc,
                 const RgbView& out, int y0, int y1);
  void (*composite)(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                    const RgbView& out, int y0, int y1);
  bool circular_blocked;  // which CircularTemp layout circ_x / circ_y use
};

const PassKernels& reference_passes();
// The table compiled for a Highway target bit (HWY_AVX2, ...), or nullptr if not compiled.
const PassKernels* simd_passes(std::int64_t hwy_target);
// Highway target bits this CPU supports (hwy::SupportedTargets()).
std::int64_t simd_supported_targets();

// ---- Per-pixel reference math, also used by the SIMD kernels for row tails. ----
namespace ref {

// Linear interpolation at `centre + offset` along a run of n samples `step` floats apart.
// The integer taps are clamped to the run (clamp to edge); the fraction comes from the
// offset alone, so it does not lose precision far from the origin. Every path samples so.
inline float sample_linear(const float* base, std::ptrdiff_t step, int n, int centre,
                           float offset) {
  const float k = std::floor(offset);
  const int i = centre + static_cast<int>(k);
  const int i0 = std::clamp(i, 0, n - 1), i1 = std::clamp(i + 1, 0, n - 1);
  const float a = base[i0 * step], b = base[i1 * step];
  return a + (offset - k) * (b - a);
}

inline float coc(const CocParams& p, float depth) {
  return p.model == CocModelKind::ThinLens
             ? glsl::cocThinLensPx(depth, p.scale_px, p.focus_m, p.max_coc_px)
             : glsl::cocFocalRangePx(depth, p.focus_m, p.focal_range_m, p.max_coc_px);
}

inline void downsample(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                       ImageView half_coc, int x, int y) {
  const int x0 = 2 * x, x1 = std::min(2 * x + 1, coc.width - 1);
  const int y0 = 2 * y, y1 = std::min(2 * y + 1, coc.height - 1);
  auto box = [&](ConstImageView v) {
    return ((v.at(x0, y0) + v.at(x1, y0)) + (v.at(x0, y1) + v.at(x1, y1))) * 0.25f;
  };
  for (int ch = 0; ch < 3; ++ch) half.c[ch].at(x, y) = box(color.c[ch]);
  half_coc.at(x, y) = box(coc);
}

// Bilinear sample at (x + ox, y + oy), clamped to the image like sample_linear.
inline float sample_bilinear(ConstImageView v, int x, int y, float ox, float oy) {
  const float kx = std::floor(ox), ky = std::floor(oy);
  const int ix = x + static_cast<int>(kx), iy = y + static_cast<int>(ky);
  const int x0 = std::clamp(ix, 0, v.width - 1), x1 = std::clamp(ix + 1, 0, v.width - 1);
  const int y0 = std::clamp(iy, 0, v.height - 1), y1 = std::clamp(iy + 1, 0, v.height - 1);
  const float fx = ox - kx, fy = oy - ky;
  const float a0 = v.at(x0, y0), b0 = v.at(x1, y0), a1 = v.at(x0, y1), b1 = v.at(x1, y1);
  const float top = a0 + fx * (b0 - a0), bottom = a1 + fx * (b1 - a1);
  return top + fy * (bottom - top);
}

inline void poisson(const PoissonParams& p, const ConstRgbView& in, ConstImageView coc,
                    const RgbView& out, int x, int y) {
  const float centre = coc.at(x, y);
  const float r = glsl::cocRadiusQuarterRes(centre);
  float sum[3] = {0, 0, 0}, wsum = 0;
  for (int i = 0; i < p.count; ++i) {
    const float ox = p.px[i] * r, oy = p.py[i] * r;
    const float s_coc = sample_bilinear(coc, x, y, ox, oy);
    const float w =
        p.depth_aware ? glsl::poissonSampleWeight(s_coc, centre, p.length[i] * r) : 1.0f;
    for (int ch = 0; ch < 3; ++ch) sum[ch] += w * sample_bilinear(in.c[ch], x, y, ox, oy);
    wsum += w;
  }
  for (int ch = 0; ch < 3; ++ch) out.c[ch].at(x, y) = sum[ch] / wsum;
}

// One Gaussian tap pass along x (dx = 1) or y (dx = 0).
inline void gauss(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int x, int y, bool along_x) {
  const float r = glsl::cocRadiusQuarterRes(coc.at(x, y));
  for (int ch = 0; ch < 3; ++ch) {
    const ConstImageView v = in.c[ch];
    float acc = 0;
    for (int i = 0; i < p.taps; ++i) {
      const float o = p.offsets[i] * r;
      const float s = along_x ? sample_linear(v.row(y), 1, v.width, x, o)
                              : sample_linear(v.data + x, v.stride, v.height, y, o);
      acc += p.weights[i] * s;
    }
    out.c[ch].at(x, y) = acc;
  }
}

inline void circ_x(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
                   const ImageView* out, int x, int y) {
  const float r = glsl::cocRadiusQuarterRes(coc.at(x, y));
  for (int ch = 0; ch < 3; ++ch) {
    float re[kMaxComponents] = {}, im[kMaxComponents] = {};
    for (int i = 0; i < p.taps; ++i) {
      const float s = sample_linear(in.c[ch].row(y), 1, in.c[ch].width, x, p.offsets[i] * r);
      for (int c = 0; c < p.components; ++c) {
        re[c] += p.x_re[c][i] * s;
        im[c] += p.x_im[c][i] * s;
      }
    }
    for (int c = 0; c < p.components; ++c) {
      out[circ_plane(c, ch, 0)].at(x, y) = re[c];
      out[circ_plane(c, ch, 1)].at(x, y) = im[c];
    }
  }
}

inline void circ_y(const CircularParams& p, const ImageView* in, ConstImageView coc,
                   const RgbView& out, int x, int y) {
  const float r = glsl::cocRadiusQuarterRes(coc.at(x, y));
  for (int ch = 0; ch < 3; ++ch) {
    float acc = 0;
    for (int i = 0; i < p.taps; ++i) {
      const float o = p.offsets[i] * r;
      for (int c = 0; c < p.components; ++c) {
        const ImageView gr = in[circ_plane(c, ch, 0)], gi = in[circ_plane(c, ch, 1)];
        acc += p.y_re[c][i] * sample_linear(gr.data + x, gr.stride, gr.height, y, o);
        acc += p.y_im[c][i] * sample_linear(gi.data + x, gi.stride, gi.height, y, o);
      }
    }
    // The kernel's negative lobes can ring below zero next to bright HDR highlights.
    out.c[ch].at(x, y) = std::max(acc, 0.0f);
  }
}

inline void composite(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                      const RgbView& out, int x, int y) {
  // The full-res pixel centre sits a quarter of a quarter-res pixel before (even) or after
  // (odd) the centre of quarter-res pixel x / 2.
  const float ox = (x & 1) ? 0.25f : -0.25f, oy = (y & 1) ? 0.25f : -0.25f;
  const int hx = x / 2, hy = y / 2;
  const glm::vec3 sharp(color.c[0].at(x, y), color.c[1].at(x, y), color.c[2].at(x, y));
  const glm::vec3 blur(sample_bilinear(blurred.c[0], hx, hy, ox, oy),
                       sample_bilinear(blurred.c[1], hx, hy, ox, oy),
                       sample_bilinear(blurred.c[2], hx, hy, ox, oy));
  const glm::vec3 o = glsl::dofComposite(sharp, blur, coc.at(x, y));
  for (int ch = 0; ch < 3; ++ch) out.c[ch].at(x, y) = o[ch];
}

}  // namespace ref
}  // namespace postfx
