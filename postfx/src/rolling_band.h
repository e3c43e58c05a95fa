// Rolling bands of rows (issue 13's working memory). A separable blur's y half reads, for
// output row y, the x half's rows y - reach .. y + reach + 1 only, so one band of a pass
// (rows [y0, y1), one per thread) keeps a ring of the x half's rows in place of a whole
// intermediate image: it runs the x half a few rows ahead of the y half, overwriting rows no
// output row still reads. Every row is the same function of the inputs whatever the split,
// so the output stays independent of the thread count.
//
// The y half (and the Poisson gather, which reads the same rows of its input) writes over the
// quarter-res colour that it reads: a band's own rows are read by the band before it writes
// them, but the rows at a band's edges are also read by its neighbours. A band writes those
// (deferred_rows) into a side buffer, and the pass copies them into place once every band is
// done.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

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
// covers rows first_row - rows .. first_row + 2 rows - 1, which holds every row a tap of an
// output row in the ring reads (at most reach + 1 from it, reach < rows).
class RowOffsets {
 public:
  RowOffsets(const RowRing& ring, int height, std::ptrdiff_t stride)
      : base_(ring.first_row - ring.rows), count_(3 * ring.rows) {
    if (count_ > kMax) throw std::length_error("RowOffsets: ring too tall");
    for (int i = 0; i < count_; ++i)
      offsets_[i] = ring.slot(std::clamp(base_ + i, 0, height - 1)) * stride;
  }
  std::ptrdiff_t operator()(int row) const { return offsets_[row - base_]; }

 private:
  static constexpr int kMax = 3 * 160;  // a ring is at most 4 + 2 x 64 + 1 rows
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

// The output rows of band [y0, y1) that a neighbour's x half reads as input: [y0, top_end)
// (the band above reads up to reach + 1 rows past its end) and [bottom_begin, y1) (the band
// below reads reach rows before its start). The side buffer holds the top ones from its row 0,
// then the bottom ones: at most 2 reach + 1 rows.
struct DeferredRows {
  int y0 = 0, y1 = 0, top_end = 0, bottom_begin = 0;
  int side_rows() const { return (top_end - y0) + (y1 - bottom_begin); }
  // The offset that maps output row y to its side buffer row, y - offset.
  int top_offset() const { return y0; }
  int bottom_offset() const { return bottom_begin - (top_end - y0); }
};
inline DeferredRows deferred_rows(int y0, int y1, int height, int reach) {
  DeferredRows d{y0, y1, y0, y1};
  if (y0 > 0) d.top_end = std::min(y1, y0 + reach + 1);
  if (y1 < height) d.bottom_begin = std::max(d.top_end, y1 - reach);
  return d;
}
inline int max_side_rows(int reach) {
  return 2 * reach + 1;
}

// One band's deferred output rows and the side buffer that holds them until the pass ends.
struct BandOutput {
  RgbImage side;
  DeferredRows rows;
  bool ran = false;
  // Room for this reach's rows (reallocated only to grow or for a new width).
  void fit(int width, int reach) {
    const int n = max_side_rows(reach);
    if (side.width() != width || side.height() < n) side = RgbImage(width, n);
  }
};

// Copies every band's deferred rows into out, once all bands of the pass have run.
inline void copy_deferred(std::vector<BandOutput>& bands, const RgbView& out) {
  for (BandOutput& b : bands) {
    if (!b.ran) continue;
    b.ran = false;
    const DeferredRows& d = b.rows;
    auto copy = [&](int y, int offset) {
      for (int ch = 0; ch < 3; ++ch)
        std::copy_n(b.side.c[ch].row(y - offset), out.width(), out.c[ch].row(y));
    };
    for (int y = d.y0; y < d.top_end; ++y) copy(y, d.top_offset());
    for (int y = d.bottom_begin; y < d.y1; ++y) copy(y, d.bottom_offset());
  }
}

// Runs the band of rows def.y0 .. def.y1 - 1: x_rows(r0, r1, ring) fills x rows [r0, r1) at
// their ring slots, and y_rows(ya, yb, ring, side, offset) writes output rows [ya, yb), row y
// to row y - offset of the side buffer (side) or of the output itself (offset 0), reading the
// x rows in the ring.
template <class XRows, class YRows>
void run_rolling_band(const DeferredRows& def, int height, int reach, int ring_size,
                      const XRows& x_rows, const YRows& y_rows) {
  const int y0 = def.y0, y1 = def.y1;
  int done = std::max(0, y0 - reach);  // the next x row to compute
  for (int ya = y0; ya < y1; ya += kBandBatch) {
    const int yb = std::min(y1, ya + kBandBatch);
    const int need = std::min(height, yb + reach + 1);
    const int first = std::max(0, need - ring_size);
    const RowRing ring{first, first % ring_size, ring_size};
    if (done < need) x_rows(done, need, ring);
    done = need;
    const int a = std::clamp(def.top_end, ya, yb), b = std::clamp(def.bottom_begin, a, yb);
    if (ya < a) y_rows(ya, a, ring, true, def.top_offset());
    if (a < b) y_rows(a, b, ring, false, 0);
    if (b < yb) y_rows(b, yb, ring, true, def.bottom_offset());
  }
}

}  // namespace postfx
