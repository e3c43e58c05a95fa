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

namespace postfx {

// The CoC pass's parameters: the GL uniform block's members (shaders/coc_params.glsl).
struct CocParams {
#include "../shaders/coc_params.glsl"
};
static_assert(sizeof(CocParams) == 8 * 4, "CocParams must match its std140 block");

// The CoC pass's parameters for a frame this wide.
CocParams make_coc_params(const CocSettings& coc, int image_width);

struct SharedKernels {
  void (*coc)(const CocParams&, ConstImageView depth, ImageView coc, int y0, int y1);
  void (*downsample)(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                     ImageView half_coc, int y0, int y1);
  void (*composite)(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                    const RgbView& out, int y0, int y1);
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

struct DownsampleShader {
  ConstRgbView color;
  ConstImageView coc;
  ivec2 fullSize() const { return ivec2(coc.width, coc.height); }
  vec4 fullColorCoc(ivec2 p) const { return rgb_coc_at(color, coc, p); }
#include "../shaders/downsample.glsl"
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
  glsl::CocShader s{p};
  return s.cocPixel(depth);
}

inline void downsample(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                       ImageView half_coc, int x, int y) {
  glsl::DownsampleShader s{color, coc};
  const glm::vec4 v = s.downsamplePixel(glm::ivec2(x, y));
  glsl::store_rgb(half, {x, y}, glm::vec3(v));
  half_coc.at(x, y) = v.w;
}

inline void composite(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                      const RgbView& out, int x, int y) {
  glsl::CompositeShader s{color, coc, blurred};
  glsl::store_rgb(out, {x, y}, s.compositePixel(glm::ivec2(x, y)));
}

}  // namespace ref
}  // namespace postfx
