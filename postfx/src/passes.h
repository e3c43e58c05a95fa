// The shared passes' row kernels (CoC, downsample, composite), one table per implementation
// (scalar reference, each SIMD target), and the shader-binding helpers every method's
// reference uses. Every kernel fills rows [y0, y1) of its output; rows never depend on
// each other's results. Each method's own passes are in postfx/methods/<name>/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "glsl.h"
#include "postfx/dof.h"
#include "postfx/image.h"
#include "rolling_band.h"

namespace postfx {

// The CoC pass's parameters: the GL uniform block's members (shaders/coc_params.glsl).
struct CocParams {
#include "../shaders/coc_params.glsl"
};
static_assert(sizeof(CocParams) == 8 * 4, "CocParams must match its std140 block");

// The CoC pass's parameters for a frame this wide.
CocParams make_coc_params(const CocSettings& coc, int image_width);

// The full-res CoC is a plane only for the methods that read it (they downsample and
// composite themselves) and for coc_map(): the shared downsample and composite take the CoC
// of each pixel from its depth, as the CoC pass would have, which saves the plane (issue 13).
struct SharedKernels {
  void (*coc)(const CocParams&, ConstImageView depth, ImageView coc, int y0, int y1);
  // The quarter-res CoC: the CoC pass's value at each pixel of the 2x2 block, averaged as
  // downsample.glsl averages the full-res CoC. It and the downsample write quarter-res row y
  // at ring.slot(y) (a streamed band's ring, or the whole image).
  void (*half_coc)(const CocParams&, ConstImageView depth, ImageView half_coc, const RowRing& ring,
                   int y0, int y1);
  void (*downsample)(const ConstRgbView& color, const RgbView& half, const RowRing& ring, int y0,
                     int y1);
  // Full-res rows [y0, y1) from the blurred quarter-res rows (their CoC unused).
  void (*composite)(const CocParams&, const ConstRgbView& color, ConstImageView depth,
                    const HalfRows& blurred, const RgbView& out, int y0, int y1);
};

const SharedKernels& reference_shared_kernels();
// The table compiled for a Highway target bit (HWY_AVX2, ...), or nullptr if not compiled.
const SharedKernels* simd_shared_kernels(std::int64_t hwy_target);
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

struct CocShader : CocParams {
#include "../shaders/coc.glsl"
};

// The downsample of the colour (CoC 0) or, from the depth, of the CoC (colour 0).
struct DownsampleShader {
  const ConstRgbView* color;
  ConstImageView depth;
  const CocParams* coc;
  ivec2 fullSize() const { return ivec2(depth.width, depth.height); }
  vec4 fullColorCoc(ivec2 p) const {
    if (color) return vec4(rgb_at(*color, p), 0.0f);
    return vec4(vec3(0.0f), CocShader{*coc}.cocPixel(depth.at(p.x, p.y)));
  }
#include "../shaders/downsample.glsl"
};

struct CompositeShader {
  ConstRgbView color;
  ConstImageView depth;
  const CocParams& coc;
  const HalfRows& blurred;
  vec3 sharpColor(ivec2 p) const { return rgb_at(color, p); }
  float fullCoc(ivec2 p) const { return CocShader{coc}.cocPixel(depth.at(p.x, p.y)); }
  ivec2 blurredSize() const { return ivec2(blurred.width(), blurred.height); }
  vec3 blurredTexel(ivec2 p) const { return rgb_at(blurred.color, ivec2(p.x, blurred.slot(p.y))); }
#include "../shaders/composite.glsl"
};

#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

// ---- Per-pixel reference math (the shaders above), also used by the SIMD kernels for row
// tails. ----
namespace ref {

inline float coc(const CocParams& p, float depth) {
  glsl::CocShader s{p};
  return s.cocPixel(depth);
}

inline float half_coc(const CocParams& p, ConstImageView depth, int x, int y) {
  glsl::DownsampleShader s{nullptr, depth, &p};
  return s.downsamplePixel(glm::ivec2(x, y)).w;
}

// Stores quarter-res pixel (x, y) at row out_y of half.
inline void downsample(const ConstRgbView& color, const RgbView& half, int out_y, int x, int y) {
  glsl::DownsampleShader s{&color, ConstImageView(nullptr, color.width(), color.height(), 0),
                           nullptr};
  glsl::store_rgb(half, {x, out_y}, glm::vec3(s.downsamplePixel(glm::ivec2(x, y))));
}

inline void composite(const CocParams& p, const ConstRgbView& color, ConstImageView depth,
                      const HalfRows& blurred, const RgbView& out, int x, int y) {
  glsl::CompositeShader s{color, depth, p, blurred};
  glsl::store_rgb(out, {x, y}, s.compositePixel(glm::ivec2(x, y)));
}

}  // namespace ref
}  // namespace postfx
