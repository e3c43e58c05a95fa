// A single-layer method's blur in rolling bands (rolling_band.h), run two ways:
// - streamed (DepthOfField::apply()): the whole chain as one banded pass. Each band makes the
//   quarter-res colour and CoC rows it reads from the frame (the shared downsample's rows) into
//   a ring, runs the method's rows from them, and composites its full-res rows from a few
//   blurred rows, so no whole quarter-res image exists (issue 13's working memory);
// - as the method's own pass, for DepthOfField's passes one by one (tests, benchmarks): from the
//   whole quarter-res colour and CoC into a whole blurred image.
// Both run the same rows through the same kernels; a band at a split recomputes the rows its
// neighbour also makes, so the output is independent of the thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

#include "method.h"
#include "passes.h"
#include "rolling_band.h"

namespace postfx {

// Ring: what make(rows) returns, a separable blur's x rows in its own layout, with bytes(); a
// one-pass gather has no x half (NoRing, and no x function).
struct NoRing {
  std::size_t bytes() const { return 0; }
};

template <class Ring>
class BandedBlur {
 public:
  using MakeRing = std::function<Ring(int rows)>;
  // x(ring, where, half, r0, r1) fills x rows [r0, r1) at their ring slots from the quarter-res
  // rows; y(ring, where, half, out, out_row0, y0, y1) writes output rows [y0, y1), row y to out's
  // row y - out_row0.
  using XHalf = std::function<void(Ring&, const RowRing&, const HalfRows&, int, int)>;
  using YHalf = std::function<void(const Ring&, const RowRing&, const HalfRows&, const RgbView&,
                                   int, int, int)>;

  // Binds the pass (named `name`) and the streamed chain to this frame's buffers and sizes the
  // bands for its clamp. The whole blurred image exists only once the passes run one by one
  // (half.color not empty).
  MethodPass prepare(const HalfRes& half, const char* name, MakeRing make, XHalf x, YHalf y) {
    half_ = half;
    make_ = std::move(make);
    x_ = std::move(x);
    y_ = std::move(y);
    bands_.resize(static_cast<std::size_t>(std::max(1, half.threads)));
    for (Band& b : bands_) fit(b);
    if (half.color.width() > 0 &&
        (blurred_.width() != half.width || blurred_.height() != half.height))
      blurred_ = RgbImage(half.width, half.height);
    streamed_ = {"streamed", nullptr, 0, [this](int band, int y0, int y1) {
                   run(bands_[static_cast<std::size_t>(band)], y0, y1, true);
                 }};
    return {name, nullptr, 0, [this](int band, int y0, int y1) {
              run(bands_[static_cast<std::size_t>(band)], y0, y1, false);
            }};
  }
  const MethodPass& streamed() const { return streamed_; }
  ConstRgbView blurred() const { return blurred_.view(); }
  std::size_t bytes() const {
    std::size_t b = blurred_.bytes();
    for (const Band& band : bands_)
      b += band.ring.bytes() + band.color.bytes() + band.coc.bytes() + band.blurred.bytes();
    return b;
  }

 private:
  struct Band {
    Ring ring;                // x rows
    RgbImage color;           // streamed: the quarter-res rows, at the x rows' slots
    Plane coc;                // and their CoC
    RgbImage blurred;         // streamed: the blurred rows the composite reads
    int width = 0, rows = 0;  // as allocated
  };
  // Blurred rows a streamed band keeps: a batch and the two before it, since the composite of
  // quarter-res row q reads rows q - 1 .. q + 1.
  static constexpr int kBlurredRows = kBandBatch + 2;

  int reach() const { return blur_reach(half_.coc_params->u_maxCocPx); }
  // Room for the frame's clamp (a game may change it between frames): grows, never shrinks.
  void fit(Band& b) {
    const int hw = half_.width, rows = ring_rows(reach(), half_.height);
    if (b.width != hw || b.rows < rows) {
      b.ring = make_(rows);
      b.color = RgbImage(hw, rows);
      b.coc = Plane(hw, rows);
      b.blurred = RgbImage(hw, kBlurredRows);
      b.width = hw;
      b.rows = rows;
    }
  }

  // Quarter-res rows [y0, y1) of the blur into blurred_, or, streamed, full-res rows 2 y0 ..
  // 2 y1 - 1 of the output: the band then blurs one row more either side, which the composite
  // reads.
  void run(Band& b, int y0, int y1, bool streamed) {
    fit(b);
    const int hh = half_.height, r = reach(), size = ring_rows(r, hh);
    const int b0 = streamed ? std::max(0, y0 - 1) : y0, b1 = streamed ? std::min(hh, y1 + 1) : y1;
    const HalfRows whole = whole_rows(half_.color, half_.coc);
    int done = std::max(0, b0 - r);  // the next quarter-res (and x) row to make
    int kept = b0;                   // streamed: the first blurred row in b.blurred
    int next = y0;                   // streamed: the next quarter-res row to composite
    for (int ya = b0; ya < b1; ya += kBandBatch) {
      const int yb = std::min(b1, ya + kBandBatch);
      // Rows the batch reads: x rows (or, for a gather, quarter-res rows) up to yb + r.
      const int need = std::min(hh, yb + r + 1);
      const int first = std::max(0, need - size);
      const RowRing where{first, first % size, size};
      const HalfRows in = streamed ? HalfRows{b.color.view(), b.coc.view(), where, hh} : whole;
      if (done < need) {
        if (streamed) make_half_rows(b, where, done, need);
        if (x_) x_(b.ring, where, in, done, need);
      }
      done = need;
      if (!streamed) {
        y_(b.ring, where, in, blurred_.view(), 0, ya, yb);
        continue;
      }
      // The last two blurred rows move to the top of the buffer, then the batch's follow them.
      const int lo = std::max(b0, ya - 2);
      if (lo != kept)
        for (int row = lo; row < ya; ++row)
          for (int ch = 0; ch < 3; ++ch)
            std::copy_n(b.blurred.c[ch].row(row - kept), hw(), b.blurred.c[ch].row(row - lo));
      kept = lo;
      y_(b.ring, where, in, b.blurred.view(), lo, ya, yb);
      // Quarter-res rows whose three blurred rows are in: all up to yb - 2, or the rest at the end.
      const int q_end = yb == hh ? y1 : std::min(y1, yb - 1);
      if (next < q_end) {
        const DepthOfField::FrameIo& f = *half_.frame;
        const HalfRows blurred{b.blurred.view(), {}, {lo, 0, kBlurredRows}, hh};
        half_.shared->composite(*half_.coc_params, f.color, f.depth, blurred, f.out, 2 * next,
                                std::min(f.out.height(), 2 * q_end));
        next = q_end;
      }
    }
  }
  // The shared downsample's quarter-res colour and CoC rows [r0, r1), at their ring slots.
  void make_half_rows(Band& b, const RowRing& where, int r0, int r1) {
    const DepthOfField::FrameIo& f = *half_.frame;
    half_.shared->downsample(f.color, b.color.view(), where, r0, r1);
    half_.shared->half_coc(*half_.coc_params, f.depth, b.coc.view(), where, r0, r1);
  }
  int hw() const { return half_.width; }

  HalfRes half_;
  MakeRing make_;
  XHalf x_;
  YHalf y_;
  std::vector<Band> bands_;
  RgbImage blurred_;  // the pass's output when the passes run one by one
  MethodPass streamed_;
};

}  // namespace postfx
