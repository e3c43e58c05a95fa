// A separable blur's x and y halves as one pass in rolling bands (rolling_band.h), for the
// methods whose y half writes over the quarter-res colour: per band (one per thread), a ring
// of the x half's rows in the method's own layout (Ring) and the side buffer of its deferred
// output rows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

#include "method.h"
#include "passes.h"
#include "rolling_band.h"

namespace postfx {

// Ring: what make(rows) returns, the x half's rows in a method's layout, with bytes().
template <class Ring>
class BandedBlur {
 public:
  using MakeRing = std::function<Ring(int rows)>;
  // x(ring, where, r0, r1) fills x rows [r0, r1); y(ring, where, out, out_row0, y0, y1) writes
  // output rows [y0, y1), row y to out's row y - out_row0.
  using XHalf = std::function<void(Ring&, const RowRing&, int, int)>;
  using YHalf = std::function<void(const Ring&, const RowRing&, const RgbView&, int, int, int)>;

  // Binds the pass (named `name`) to this frame's buffers and sizes the bands for its clamp.
  MethodPass prepare(const HalfRes& half, const char* name, MakeRing make, XHalf x, YHalf y) {
    half_ = half;
    make_ = std::move(make);
    x_ = std::move(x);
    y_ = std::move(y);
    const std::size_t n = static_cast<std::size_t>(std::max(1, half.threads));
    bands_.clear();
    bands_.resize(n);
    outputs_.resize(n);
    for (std::size_t i = 0; i < n; ++i) fit(i);
    return {name, nullptr, 0,
            [this](int band, int y0, int y1) { run(static_cast<std::size_t>(band), y0, y1); },
            [this] { copy_deferred(outputs_, half_.color); }};
  }
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const Band& band : bands_) b += band.ring.bytes();
    for (const BandOutput& o : outputs_) b += o.side.bytes();
    return b;
  }

 private:
  struct Band {
    Ring ring;
    int width = 0, rows = 0;  // as allocated
  };
  int reach() const { return blur_reach(half_.coc_params->u_maxCocPx); }
  // Room for the frame's clamp (a game may change it between frames): grows, never shrinks.
  void fit(std::size_t i) {
    Band& b = bands_[i];
    const int hw = half_.color.width(), rows = ring_rows(reach(), half_.color.height());
    if (b.width != hw || b.rows < rows) {
      b.ring = make_(rows);
      b.width = hw;
      b.rows = rows;
    }
    outputs_[i].fit(hw, reach());
  }
  void run(std::size_t i, int y0, int y1) {
    fit(i);
    Ring& ring = bands_[i].ring;
    BandOutput& out = outputs_[i];
    const int hh = half_.color.height(), r = reach();
    out.rows = deferred_rows(y0, y1, hh, r);
    out.ran = true;
    const RgbView side = out.side.view();
    run_rolling_band(
        out.rows, hh, r, ring_rows(r, hh),
        [&](int r0, int r1, const RowRing& where) { x_(ring, where, r0, r1); },
        [&](int ya, int yb, const RowRing& where, bool to_side, int offset) {
          y_(ring, where, to_side ? side : half_.color, offset, ya, yb);
        });
  }

  HalfRes half_;
  MakeRing make_;
  XHalf x_;
  YHalf y_;
  std::vector<Band> bands_;
  std::vector<BandOutput> outputs_;
};

}  // namespace postfx
