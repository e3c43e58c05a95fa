// Separable Gaussian (the seed's method 2): an x pass and a y pass, each spreading its taps
// over the pixel's own CoC radius.
#pragma once

#include <cstdint>
#include <vector>

#include "passes.h"
#include "rolling_band.h"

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

// blur_x fills x rows [y0, y1) of `out` at their ring slots (a rolling band's rows) from the
// quarter-res rows `half`; blur_y writes output rows [y0, y1), row y to out's row y - out_row0,
// from the x rows `in` in the ring and half's CoC.
struct GaussianKernels {
  void (*blur_x)(const GaussParams&, const HalfRows& half, const RgbView& out, const RowRing& ring,
                 int y0, int y1);
  void (*blur_y)(const GaussParams&, const ConstRgbView& in, const RowRing& ring,
                 const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1);
};
const GaussianKernels& gaussian_reference_kernels();
const GaussianKernels* gaussian_simd_kernels(std::int64_t hwy_target);

namespace glsl {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
// `in` holds the rows of in_ring (the y pass's source is the x pass's band of rows); `half`
// the CoC and the image's size.
struct GaussianShader {
  const GaussParams& params;
  ConstRgbView in;
  const RowRing& in_ring;
  const HalfRows& half;
  int u_gaussTaps;
  ivec2 gaussSourceSize() const { return ivec2(half.width(), half.height); }
  vec3 gaussSource(ivec2 p) const { return rgb_at(in, ivec2(p.x, in_ring.slot(p.y))); }
  float gaussCentreCoc(ivec2 p) const { return half.coc.at(p.x, half.slot(p.y)); }
  float gaussTapOffset(int i) const { return params.offsets[i]; }
  float gaussTapWeight(int i) const { return params.weights[i]; }
#include "gaussian.glsl"
};
#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

namespace ref {
// One Gaussian tap pass along x or y at pixel (x, y), read from in (rows as in_ring places
// them), the CoC from half, stored at row out_y of out.
inline void gauss(const GaussParams& p, const ConstRgbView& in, const RowRing& in_ring,
                  const HalfRows& half, const RgbView& out, int out_y, int x, int y, bool along_x) {
  glsl::GaussianShader s{p, in, in_ring, half, p.taps};
  glsl::store_rgb(out, {x, out_y}, s.gaussianPixel(glm::ivec2(x, y), along_x ? 1 : 0));
}
}  // namespace ref

}  // namespace postfx
