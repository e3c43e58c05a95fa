// Rolling bands of rows (issue 13's working memory). A separable blur's y half reads, for
// output row y, the x half's rows y - reach .. y + reach + 1 only (and the Poisson gather the
// same rows of its input), so one band of a pass (rows [y0, y1), one per thread) keeps a ring
// of those rows in place of a whole intermediate image: it makes them a few rows ahead of the
// output rows, overwriting rows no output row still reads. Every row is the same function of
// the inputs whatever the split, so the output stays independent of the thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "postfx/image.h"

namespace postfx {

// Where row r of an intermediate lives: a ring of `rows` rows holding rows first_row ..
// first_row + rows - 1, row first_row at slot first_slot. {0, 0, height} is a whole image.
struct RowRing {
  int first_row = 0, first_slot = 0, rows = 1;
  int slot(int r) const {
    const int s = r - first_row + first_slot;
    return s < rows ? s : s - rows;
  }
};

// The flat offsets (slot x stride) of the rows a y half reads, by row before clamping to
// the image: the clamp and the ring's wrap looked up once per call instead of per tap. It
// covers the ring's rows and kReach more either side, which holds every row a tap of an output
// row in the ring reads (at most reach + 1 from it), even where the ring is the whole of a
// small image and the reach is larger than the ring.
class RowOffsets {
 public:
  RowOffsets(const RowRing& ring, int height, std::ptrdiff_t stride)
      : RowOffsets(ring, height, stride, ring.first_row, ring.first_row + ring.rows) {}
  // The rows that output rows [y0, y1) read (a gather's rows, in a ring or a whole image).
  RowOffsets(const RowRing& ring, int height, std::ptrdiff_t stride, int y0, int y1)
      : base_(y0 - kReach), count_(y1 - y0 + 2 * kReach) {
    if (count_ > kMax) throw std::length_error("RowOffsets: ring too tall");
    for (int i = 0; i < count_; ++i)
      offsets_[i] = ring.slot(std::clamp(base_ + i, 0, height - 1)) * stride;
  }
  static constexpr int kMaxRows = 160;  // output rows [y0, y1) one table covers
  std::ptrdiff_t operator()(int row) const { return offsets_[row - base_]; }

 private:
  static constexpr int kReach = 64 + 2;  // the largest reach (a 256 px clamp) and its next row
  static constexpr int kMax = kMaxRows + 2 * kReach;  // a ring is at most 4 + 2 x 64 + 1 rows
  int base_, count_;
  std::ptrdiff_t offsets_[kMax];
};

// Rows either side of an output row that a y half reads (linearTaps at offsets of at most the
// CoC radius, which the CoC pass clamps to max_coc_px / 4 quarter-res pixels): below y, the
// ceiling of the radius; above, one more for the interpolation's second row.
inline int blur_reach(float max_coc_px) {
  return static_cast<int>(std::ceil(max_coc_px * 0.25f));
}

// Output rows a y half runs at a time: a few rows amortise its per-call set-up.
inline constexpr int kBandBatch = 4;

// The ring a band needs for this reach: every x row the batch's y rows read.
inline int ring_rows(int reach, int height) {
  return std::min(height, kBandBatch + 2 * reach + 1);
}

// Quarter-res rows as a pass reads them: the colour and CoC of an image `height` rows tall,
// row r at ring.slot(r) of the planes (the whole image: ring {0, 0, height}). A streamed
// band's rows (banded_blur.h) live in rings; the passes run one by one read whole images.
struct HalfRows {
  ConstRgbView color;
  ConstImageView coc;  // empty where a pass reads no CoC (the composite's blurred rows)
  RowRing ring;
  int height = 0;
  int width() const { return color.width(); }
  int slot(int r) const { return ring.slot(r); }
};
inline HalfRows whole_rows(const ConstRgbView& color, ConstImageView coc) {
  return {color, coc, {0, 0, color.height()}, color.height()};
}

}  // namespace postfx
