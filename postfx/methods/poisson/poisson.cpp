// The Poisson method's module: its registry entry, tables, reference rows and CPU chain.
#include "poisson.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "method.h"
#include "postfx/kernels.h"
#include "rolling_band.h"

namespace postfx {
namespace {

void gather_rows(const PoissonParams& p, const ConstRgbView& in, ConstImageView coc,
                 const RgbView& out, int out_row0, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::poisson(p, in, coc, out, out_row0, x, y);
}

MethodInfo info() {
  MethodInfo m;
  m.name = "poisson";
  m.summary = "Poisson-disc gather, one pass (the seed's method 1)";
  m.params = {
      {"points", ParamKind::Integer, 12, 64, 32, "samples in the disc, 12..64"},
      {"halo-fix", ParamKind::Switch, 0, 1, 1,
       "depth-aware sample weights, so sharp foreground does not bleed onto the blur"},
  };
  for (int n : {12, 16, 24, 32, 48, 64}) {
    const char* tier = n == 16 ? "low" : n == 32 ? "medium" : n == 64 ? "high" : "";
    m.presets.push_back({"poisson" + std::to_string(n), tier, {{"points", n}}});
  }
  m.presets.push_back({"poisson32-no-halo-fix", "", {{"points", 32}, {"halo-fix", 0}}});
  return m;
}

std::string validate(const MethodParams& params) {
  const double n = param_value(*find_method("poisson"), params, "points");
  if (!(n >= 12 && n <= 64) || n != std::floor(n)) return "Poisson points must be 12..64";
  return {};
}

class PoissonChain final : public MethodChain {
 public:
  PoissonChain(const MethodParams& params, std::int64_t target)
      : tables_(make_poisson_tables(params)),
        kernels_(target == 0 ? &poisson_reference_kernels() : poisson_simd_kernels(target)) {
    p_ = {static_cast<int>(tables_.x.size()), tables_.x.data(), tables_.y.data(),
          tables_.length.data(), tables_.depth_aware};
  }
  // The gather writes over the quarter-res colour it reads, in a band of rows per thread
  // (rolling_band.h): input row y is read by output rows y - reach - 1 .. y + reach, so each
  // output row waits in a small ring until the band has made the row `reach` below it; the
  // rows a neighbouring band reads go to the side buffer until every band is done.
  void prepare(const HalfRes& half) override {
    half_ = half;
    const std::size_t n = static_cast<std::size_t>(std::max(1, half.threads));
    pending_.clear();
    pending_.resize(n);
    outputs_.resize(n);
    for (std::size_t i = 0; i < n; ++i) fit(i);
    passes_ = {
        {"gather", nullptr, 0,
         [this](int band, int y0, int y1) { run_band(static_cast<std::size_t>(band), y0, y1); },
         [this] { copy_deferred(outputs_, half_.color); }}};
  }
  const std::vector<MethodPass>& passes() const override { return passes_; }
  ConstRgbView blurred() const override { return half_.color; }
  std::size_t working_bytes() const override {
    std::size_t b = 0;
    for (const RgbImage& p : pending_) b += p.bytes();
    for (const BandOutput& o : outputs_) b += o.side.bytes();
    return b;
  }

 private:
  int reach() const { return blur_reach(half_.coc_params->u_maxCocPx); }
  // Room for the frame's clamp (a game may change it between frames): grows, never shrinks.
  void fit(std::size_t i) {
    const int hw = half_.color.width(), lag = reach() + 1;
    if (pending_[i].width() != hw || pending_[i].height() < lag) pending_[i] = RgbImage(hw, lag);
    outputs_[i].fit(hw, reach());
  }
  void run_band(std::size_t i, int y0, int y1) {
    fit(i);
    const int hh = half_.color.height(), r = reach(), lag = r + 1;
    const RgbView pending = pending_[i].view();
    BandOutput& out = outputs_[i];
    out.rows = deferred_rows(y0, y1, hh, r);
    out.ran = true;
    const DeferredRows& d = out.rows;
    // Output row y from its ring slot to the side buffer or into place.
    auto flush = [&](int y) {
      const bool top = y < d.top_end, bottom = y >= d.bottom_begin;
      for (int ch = 0; ch < 3; ++ch) {
        float* to = top      ? out.side.c[ch].row(y - d.top_offset())
                    : bottom ? out.side.c[ch].row(y - d.bottom_offset())
                             : half_.color.c[ch].row(y);
        std::copy_n(pending.c[ch].row(y % lag), pending.width(), to);
      }
    };
    for (int y = y0; y < y1; ++y) {
      kernels_->gather(p_, half_.color, half_.coc, pending, y - y % lag, y, y + 1);
      if (y - r >= y0) flush(y - r);
    }
    for (int y = std::max(y0, y1 - r); y < y1; ++y) flush(y);
  }

  PoissonTables tables_;
  const PoissonKernels* kernels_;
  PoissonParams p_{};
  HalfRes half_;
  std::vector<RgbImage> pending_;    // per band: the gathered rows not yet written
  std::vector<BandOutput> outputs_;  // per band: its deferred rows
  std::vector<MethodPass> passes_;
};

}  // namespace

PoissonTables make_poisson_tables(const MethodParams& params) {
  PoissonTables t;
  const MethodInfo& m = *find_method("poisson");
  const int n = static_cast<int>(param_value(m, params, "points"));
  for (const Point2& p : make_poisson_disc(n).points) {
    t.x.push_back(p.x);
    t.y.push_back(p.y);
    t.length.push_back(std::hypot(p.x, p.y));
  }
  t.depth_aware = param_value(m, params, "halo-fix") != 0;
  return t;
}

const PoissonKernels& poisson_reference_kernels() {
  static const PoissonKernels table{gather_rows};
  return table;
}

const MethodModule& poisson_module() {
  static const MethodModule m{info(), {"gather"}, false,
                              false,  validate,   make_chain_of<PoissonChain>};
  return m;
}

}  // namespace postfx
