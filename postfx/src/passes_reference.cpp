// The scalar reference path: plain loops over the per-pixel math of passes.h, which in turn
// calls the shared shader source. Slow and exact; every SIMD target is tested against it.
#include "passes.h"

namespace postfx {
namespace {

void coc_rows(const CocParams& p, ConstImageView depth, ImageView coc, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) coc.at(x, y) = ref::coc(p, depth.at(x, y));
}

void downsample_rows(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                     ImageView half_coc, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half_coc.width; ++x) ref::downsample(color, coc, half, half_coc, x, y);
}

void poisson_rows(const PoissonParams& p, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::poisson(p, in, coc, out, x, y);
}

void gauss_x_rows(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::gauss(p, in, coc, out, x, y, true);
}

void gauss_y_rows(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                  const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::gauss(p, in, coc, out, x, y, false);
}

void circ_x_rows(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
                 const CircularTemp& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::circ_x(p, in, coc, out.planes.data(), x, y);
}

void circ_y_rows(const CircularParams& p, const CircularTemp& in, ConstImageView coc,
                 const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::circ_y(p, in.planes.data(), coc, out, x, y);
}

void composite_rows(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                    const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::composite(color, coc, blurred, out, x, y);
}

}  // namespace

const PassKernels& reference_passes() {
  static const PassKernels table{coc_rows,     downsample_rows, poisson_rows,
                                 gauss_x_rows, gauss_y_rows,    circ_x_rows,
                                 circ_y_rows,  composite_rows,  false};
  return table;
}

}  // namespace postfx
