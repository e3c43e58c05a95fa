// Poisson-disc gather (the seed's method 1): one pass, each quarter-res pixel averaging
// samples of a Poisson disc scaled by its own CoC, weighted by eq. 3.10 made robust.
#pragma once

#include <cstdint>
#include <vector>

#include "passes.h"
#include "rolling_band.h"

namespace postfx {

struct PoissonParams {
  int count;
  const float* px;
  const float* py;
  const float* length;  // |(px, py)|
  bool depth_aware;
};

// The disc's points as plain arrays, which the GL path uploads as they are.
struct PoissonTables {
  std::vector<float> x, y, length;
  bool depth_aware = true;
};
PoissonTables make_poisson_tables(const MethodParams& params);

// Gathers rows [y0, y1) from the quarter-res rows `in`, row y into out's row y - out_row0.
struct PoissonKernels {
  void (*gather)(const PoissonParams&, const HalfRows& in, const RgbView& out, int out_row0, int y0,
                 int y1);
};
const PoissonKernels& poisson_reference_kernels();
const PoissonKernels* poisson_simd_kernels(std::int64_t hwy_target);

namespace glsl {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
struct PoissonShader {
  const PoissonParams& params;
  const HalfRows& in;
  int u_poissonCount, u_poissonDepthAware;
  ivec2 halfSize() const { return ivec2(in.width(), in.height); }
  vec4 halfTexel(ivec2 p) const { return rgb_coc_at(in.color, in.coc, ivec2(p.x, in.slot(p.y))); }
  vec2 poissonPoint(int i) const { return vec2(params.px[i], params.py[i]); }
  float poissonLength(int i) const { return params.length[i]; }
#include "poisson.glsl"
};
#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

namespace ref {
// Stores pixel (x, y) at row y - out_row0 of out.
inline void poisson(const PoissonParams& p, const HalfRows& in, const RgbView& out, int out_row0,
                    int x, int y) {
  glsl::PoissonShader s{p, in, p.count, p.depth_aware ? 1 : 0};
  glsl::store_rgb(out, {x, y - out_row0}, s.poissonPixel(glm::ivec2(x, y)));
}
}  // namespace ref

}  // namespace postfx
