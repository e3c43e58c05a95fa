// The Poisson method's module: its registry entry, tables, reference rows and CPU chain.
#include "poisson.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "banded_blur.h"
#include "method.h"
#include "postfx/kernels.h"

namespace postfx {
namespace {

void gather_rows(const PoissonParams& p, const HalfRows& in, const RgbView& out, int out_row0,
                 int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < in.width(); ++x) ref::poisson(p, in, out, out_row0, x, y);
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
  // One pass in a rolling band per thread (banded_blur.h): output row y reads input rows
  // y - reach .. y + reach + 1, so streamed, a band keeps only those quarter-res rows (made
  // from the frame as it goes) and composites its full-res rows.
  void prepare(const HalfRes& half) override {
    passes_ = {band_.prepare(
        half, "gather", [](int) { return NoRing{}; }, nullptr,
        [this](const NoRing&, const RowRing&, const HalfRows& in, const RgbView& out, int out_row0,
               int y0, int y1) { kernels_->gather(p_, in, out, out_row0, y0, y1); })};
  }
  const std::vector<MethodPass>& passes() const override { return passes_; }
  ConstRgbView blurred() const override { return band_.blurred(); }
  const MethodPass* streamed() const override { return &band_.streamed(); }
  std::size_t working_bytes() const override { return band_.bytes(); }

 private:
  PoissonTables tables_;
  const PoissonKernels* kernels_;
  PoissonParams p_{};
  BandedBlur<NoRing> band_;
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
  static const MethodModule m{
      info(), {"gather"}, false, false, validate, make_chain_of<PoissonChain>, true};
  return m;
}

}  // namespace postfx
