// The scalar reference of the shared passes: plain loops over the per-pixel math of passes.h,
// which in turn calls the shared shader source. Slow and exact; every SIMD target is tested
// against it. Each method's reference rows are in its own folder.
#include "passes.h"

namespace postfx {
namespace {

void coc_rows(const CocParams& p, ConstImageView depth, ImageView coc, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) coc.at(x, y) = ref::coc(p, depth.at(x, y));
}

void half_coc_rows(const CocParams& p, ConstImageView depth, ImageView half_coc,
                   const RowRing& ring, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half_coc.width; ++x)
      half_coc.at(x, ring.slot(y)) = ref::half_coc(p, depth, x, y);
}

void downsample_rows(const ConstRgbView& color, const RgbView& half, const RowRing& ring, int y0,
                     int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half.width(); ++x) ref::downsample(color, half, ring.slot(y), x, y);
}

void composite_rows(const CocParams& p, const ConstRgbView& color, ConstImageView depth,
                    const HalfRows& blurred, const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < out.width(); ++x) ref::composite(p, color, depth, blurred, out, x, y);
}

}  // namespace

const SharedKernels& reference_shared_kernels() {
  static const SharedKernels table{coc_rows, half_coc_rows, downsample_rows, composite_rows};
  return table;
}

}  // namespace postfx
