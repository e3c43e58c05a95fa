// Separable Gaussian (the seed's method 2): an x pass and a y pass, each spreading its taps
// over the pixel's own CoC radius.
#pragma once

#include <cstdint>
#include <vector>

#include "passes.h"

namespace postfx {

struct GaussParams {
  int taps;
  const float* offsets;  // normalised: -1..1
  const float* weights;
};

// Offsets and weights as plain arrays, which the GL path uploads as they are.
struct GaussianTables {
  std::vector<float> offsets, weights;
};
GaussianTables make_gaussian_tables(const MethodParams& params);

struct GaussianKernels {
  void (*blur_x)(const GaussParams&, const ConstRgbView& in, ConstImageView coc, const RgbView& out,
                 int y0, int y1);
  void (*blur_y)(const GaussParams&, const ConstRgbView& in, ConstImageView coc, const RgbView& out,
                 int y0, int y1);
};
const GaussianKernels& gaussian_reference_kernels();
const GaussianKernels* gaussian_simd_kernels(std::int64_t hwy_target);

namespace glsl {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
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
#include "gaussian.glsl"
};
#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

namespace ref {
// One Gaussian tap pass along x or y.
inline void gauss(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int x, int y, bool along_x) {
  glsl::GaussianShader s{p, in, coc, p.taps};
  glsl::store_rgb(out, {x, y}, s.gaussianPixel(glm::ivec2(x, y), along_x ? 1 : 0));
}
}  // namespace ref

}  // namespace postfx
