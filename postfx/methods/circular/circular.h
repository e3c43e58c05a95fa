// Circular separable complex-kernel convolution (Niemitalo's kernels, as Garcia 2017 uses
// them): an x pass of complex weights per component, then Niemitalo's real y pass.
#pragma once

#include <cstdint>
#include <vector>

#include "passes.h"
#include "rolling_band.h"

namespace postfx {

inline constexpr int kMaxComponents = glsl::kMaxCircularComponents;
inline constexpr int kMaxTaps = 129;

struct CircularParams {
  int components, taps;
  const float* offsets;  // normalised: -1..1
  const float* x_re[kMaxComponents];
  const float* x_im[kMaxComponents];
  const float* y_re[kMaxComponents];  // Niemitalo's weight for g_r
  const float* y_im[kMaxComponents];  // and for g_i
};

// Offsets and weights as plain arrays, which the GL path uploads as they are. Per component,
// per tap: the x pass's complex weight and the y pass's two real weights.
struct CircularTables {
  int components = 0;
  std::vector<float> offsets;  // normalised offsets, -1..1
  std::vector<std::vector<float>> x_re, x_im, y_re, y_im;
};
CircularTables make_circular_tables(const MethodParams& params);

// Circular x-pass planes: index (component * 3 + channel) * 2 + (0 real, 1 imaginary).
inline int circ_plane(int component, int channel, int part) {
  return (component * 3 + channel) * 2 + part;
}

// The circular x pass's output, in the layout of the implementation that made it: the
// reference keeps 6C planes (circ_plane order); the SIMD targets keep one plane whose rows
// interleave, per block of one vector of pixels, the 6C values of those pixels, so the y
// pass reads one stream per row instead of 6C. Either holds the rows of a RowRing: a rolling
// band's, not the whole image.
struct CircularTemp {
  std::vector<ImageView> planes;  // reference
  ImageView blocked;              // SIMD: width 6C * (half-res stride)
};

// blur_x fills x rows [y0, y1) at their ring slots from the quarter-res rows `half`; blur_y
// writes output rows [y0, y1), row y to out's row y - out_row0, from the x rows in the ring
// and half's CoC.
struct CircularKernels {
  void (*blur_x)(const CircularParams&, const HalfRows& half, const CircularTemp& out,
                 const RowRing& ring, int y0, int y1);
  void (*blur_y)(const CircularParams&, const CircularTemp& in, const RowRing& ring,
                 const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1);
};
const CircularKernels& circular_reference_kernels();
const CircularKernels* circular_simd_kernels(std::int64_t hwy_target);

namespace glsl {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
struct CircularXShader {
  const CircularParams& params;
  const HalfRows& half;
  const ImageView* out;
  const RowRing& ring;
  int u_circComponents, u_circTaps;
  ivec2 halfSize() const { return ivec2(half.width(), half.height); }
  vec4 halfTexel(ivec2 p) const {
    return rgb_coc_at(half.color, half.coc, ivec2(p.x, half.slot(p.y)));
  }
  float circTapOffset(int i) const { return params.offsets[i]; }
  vec2 circXWeight(int c, int i) const { return vec2(params.x_re[c][i], params.x_im[c][i]); }
  void storeCircularX(ivec2 p, int c, vec3 re, vec3 im) const {
    for (int ch = 0; ch < 3; ++ch) {
      out[circ_plane(c, ch, 0)].at(p.x, ring.slot(p.y)) = re[ch];
      out[circ_plane(c, ch, 1)].at(p.x, ring.slot(p.y)) = im[ch];
    }
  }
#include "circular_x.glsl"
};
struct CircularYShader {
  const CircularParams& params;
  const ImageView* in;
  const RowRing& ring;
  const HalfRows& half;
  int u_circComponents, u_circTaps;
  ivec2 halfSize() const { return ivec2(half.width(), half.height); }
  float circCentreCoc(ivec2 p) const { return half.coc.at(p.x, half.slot(p.y)); }
  vec3 circXTexel(int c, int part, ivec2 p) const {
    const int y = ring.slot(p.y);
    return vec3(in[circ_plane(c, 0, part)].at(p.x, y), in[circ_plane(c, 1, part)].at(p.x, y),
                in[circ_plane(c, 2, part)].at(p.x, y));
  }
  float circTapOffset(int i) const { return params.offsets[i]; }
  vec2 circYWeight(int c, int i) const { return vec2(params.y_re[c][i], params.y_im[c][i]); }
#include "circular_y.glsl"
};
#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

namespace ref {
inline void circ_x(const CircularParams& p, const HalfRows& half, const ImageView* out,
                   const RowRing& ring, int x, int y) {
  glsl::CircularXShader s{p, half, out, ring, p.components, p.taps};
  s.circularXPixel(glm::ivec2(x, y));
}

// Stores pixel (x, y) at row y - out_row0 of out.
inline void circ_y(const CircularParams& p, const ImageView* in, const RowRing& ring,
                   const HalfRows& half, const RgbView& out, int out_row0, int x, int y) {
  glsl::CircularYShader s{p, in, ring, half, p.components, p.taps};
  glsl::store_rgb(out, {x, y - out_row0}, s.circularYPixel(glm::ivec2(x, y)));
}
}  // namespace ref

}  // namespace postfx
