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

inline constexpr int kMaxComponents = glsl::kMaxCircularComponents;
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

// ---- The shared shader sources as C++: each pass's file in shaders/ is included in a
// struct whose members stand for the GL path's uniforms, texel fetches and image stores. ----
namespace glsl {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"

inline vec3 rgb_at(const ConstRgbView& v, ivec2 p) {
  return vec3(v.c[0].at(p.x, p.y), v.c[1].at(p.x, p.y), v.c[2].at(p.x, p.y));
}
inline vec4 rgb_coc_at(const ConstRgbView& v, ConstImageView coc, ivec2 p) {
  return vec4(rgb_at(v, p), coc.at(p.x, p.y));
}
inline void store_rgb(const RgbView& v, ivec2 p, vec3 value) {
  for (int ch = 0; ch < 3; ++ch) v.c[ch].at(p.x, p.y) = value[ch];
}

struct CocShader {
  int u_cocModel;
  float u_scalePx, u_focusM, u_focalRangeM, u_maxCocPx;
#include "../shaders/coc.glsl"
};

struct DownsampleShader {
  ConstRgbView color;
  ConstImageView coc;
  ivec2 fullSize() const { return ivec2(coc.width, coc.height); }
  vec4 fullColorCoc(ivec2 p) const { return rgb_coc_at(color, coc, p); }
#include "../shaders/downsample.glsl"
};

struct PoissonShader {
  const PoissonParams& params;
  ConstRgbView in;
  ConstImageView coc;
  int u_poissonCount, u_poissonDepthAware;
  ivec2 halfSize() const { return ivec2(coc.width, coc.height); }
  vec4 halfTexel(ivec2 p) const { return rgb_coc_at(in, coc, p); }
  vec2 poissonPoint(int i) const { return vec2(params.px[i], params.py[i]); }
  float poissonLength(int i) const { return params.length[i]; }
#include "../shaders/poisson.glsl"
};

struct GaussianShader {
  const GaussParams& params;
  ConstRgbView in;
  ConstImageView coc;
  int u_gaussTaps;
  ivec2 gaussSourceSize() const { return ivec2(in.c[0].width, in.c[0].height); }
  vec3 gaussSource(ivec2 p) const { return rgb_at(in, p); }
  float gaussCentreCoc(ivec2 p) const { return coc.at(p.x, p.y); }
  float gaussTapOffset(int i) const { return params.offsets[i]; }
  float gaussTapWeight(int i) const { return params.weights[i]; }
#include "../shaders/gaussian.glsl"
};

struct CircularXShader {
  const CircularParams& params;
  ConstRgbView in;
  ConstImageView coc;
  const ImageView* out;
  int u_circComponents, u_circTaps;
  ivec2 halfSize() const { return ivec2(coc.width, coc.height); }
  vec4 halfTexel(ivec2 p) const { return rgb_coc_at(in, coc, p); }
  float circTapOffset(int i) const { return params.offsets[i]; }
  vec2 circXWeight(int c, int i) const { return vec2(params.x_re[c][i], params.x_im[c][i]); }
  void storeCircularX(ivec2 p, int c, vec3 re, vec3 im) const {
    for (int ch = 0; ch < 3; ++ch) {
      out[circ_plane(c, ch, 0)].at(p.x, p.y) = re[ch];
      out[circ_plane(c, ch, 1)].at(p.x, p.y) = im[ch];
    }
  }
#include "../shaders/circular_x.glsl"
};

struct CircularYShader {
  const CircularParams& params;
  const ImageView* in;
  ConstImageView coc;
  int u_circComponents, u_circTaps;
  ivec2 halfSize() const { return ivec2(coc.width, coc.height); }
  float circCentreCoc(ivec2 p) const { return coc.at(p.x, p.y); }
  vec3 circXTexel(int c, int part, ivec2 p) const {
    return vec3(in[circ_plane(c, 0, part)].at(p.x, p.y), in[circ_plane(c, 1, part)].at(p.x, p.y),
                in[circ_plane(c, 2, part)].at(p.x, p.y));
  }
  float circTapOffset(int i) const { return params.offsets[i]; }
  vec2 circYWeight(int c, int i) const { return vec2(params.y_re[c][i], params.y_im[c][i]); }
#include "../shaders/circular_y.glsl"
};

struct CompositeShader {
  ConstRgbView color;
  ConstImageView coc;
  ConstRgbView blurred;
  vec3 sharpColor(ivec2 p) const { return rgb_at(color, p); }
  float fullCoc(ivec2 p) const { return coc.at(p.x, p.y); }
  ivec2 blurredSize() const { return ivec2(blurred.width(), blurred.height()); }
  vec3 blurredTexel(ivec2 p) const { return rgb_at(blurred, p); }
#include "../shaders/composite.glsl"
};

#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

// ---- Per-pixel reference math (the shaders above), also used by the SIMD kernels for row
// tails. ----
namespace ref {

inline float coc(const CocParams& p, float depth) {
  glsl::CocShader s{p.model == CocModelKind::ThinLens ? 0 : 1, p.scale_px, p.focus_m,
                    p.focal_range_m, p.max_coc_px};
  return s.cocPixel(depth);
}

inline void downsample(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                       ImageView half_coc, int x, int y) {
  glsl::DownsampleShader s{color, coc};
  const glm::vec4 v = s.downsamplePixel(glm::ivec2(x, y));
  glsl::store_rgb(half, {x, y}, glm::vec3(v));
  half_coc.at(x, y) = v.w;
}

inline void poisson(const PoissonParams& p, const ConstRgbView& in, ConstImageView coc,
                    const RgbView& out, int x, int y) {
  glsl::PoissonShader s{p, in, coc, p.count, p.depth_aware ? 1 : 0};
  glsl::store_rgb(out, {x, y}, s.poissonPixel(glm::ivec2(x, y)));
}

// One Gaussian tap pass along x or y.
inline void gauss(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int x, int y, bool along_x) {
  glsl::GaussianShader s{p, in, coc, p.taps};
  glsl::store_rgb(out, {x, y}, s.gaussianPixel(glm::ivec2(x, y), along_x ? 1 : 0));
}

inline void circ_x(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
                   const ImageView* out, int x, int y) {
  glsl::CircularXShader s{p, in, coc, out, p.components, p.taps};
  s.circularXPixel(glm::ivec2(x, y));
}

inline void circ_y(const CircularParams& p, const ImageView* in, ConstImageView coc,
                   const RgbView& out, int x, int y) {
  glsl::CircularYShader s{p, in, coc, p.components, p.taps};
  glsl::store_rgb(out, {x, y}, s.circularYPixel(glm::ivec2(x, y)));
}

inline void composite(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                      const RgbView& out, int x, int y) {
  glsl::CompositeShader s{color, coc, blurred};
  glsl::store_rgb(out, {x, y}, s.compositePixel(glm::ivec2(x, y)));
}

}  // namespace ref
}  // namespace postfx
