// The Gaussian method's module: its registry entry, tables, reference rows and CPU chain.
#include "gaussian.h"

#include <cmath>
#include <memory>

#include "banded_blur.h"
#include "method.h"
#include "postfx/kernels.h"

namespace postfx {
namespace {

void blur_x_rows(const GaussParams& p, const HalfRows& half, const RgbView& out,
                 const RowRing& ring, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half.width(); ++x)
      ref::gauss(p, half.color, half.ring, half, out, ring.slot(y), x, y, true);
}

void blur_y_rows(const GaussParams& p, const ConstRgbView& in, const RowRing& ring,
                 const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half.width(); ++x)
      ref::gauss(p, in, ring, half, out, y - out_row0, x, y, false);
}

MethodInfo info() {
  MethodInfo m;
  m.name = "gaussian";
  m.summary = "separable Gaussian, an x and a y pass (the seed's method 2)";
  m.params = {
      {"taps", ParamKind::OddInteger, 3, 63, 13, "taps per pass, odd, 3..63"},
      {"sigma", ParamKind::Number, 0.05, 4, 0.5, "sigma in CoC radii, (0.05, 4]"},
  };
  const char* tiers[] = {"low", "medium", "high"};
  int i = 0;
  for (int n : {7, 13, 25})
    m.presets.push_back({"gaussian" + std::to_string(n), tiers[i++], {{"taps", n}}});
  return m;
}

std::string validate(const MethodParams& params) {
  const MethodInfo& m = *find_method("gaussian");
  const double taps = param_value(m, params, "taps");
  const double sigma = param_value(m, params, "sigma");
  if (!(taps >= 3 && taps <= 63) || taps != std::floor(taps) || static_cast<int>(taps) % 2 == 0)
    return "Gaussian taps must be odd, 3..63";
  if (!std::isfinite(sigma) || sigma <= 0.05 || sigma > 4.0)
    return "Gaussian sigma must be in (0.05, 4] CoC radii";
  return {};
}

class GaussianChain final : public MethodChain {
 public:
  GaussianChain(const MethodParams& params, std::int64_t target)
      : tables_(make_gaussian_tables(params)),
        kernels_(target == 0 ? &gaussian_reference_kernels() : gaussian_simd_kernels(target)) {
    p_ = {static_cast<int>(tables_.offsets.size()), tables_.offsets.data(), tables_.weights.data()};
  }
  // One pass, the x and y halves in a rolling band per thread (banded_blur.h): the x half's
  // output is kept for a few rows, not for the whole image; streamed, the band also makes the
  // quarter-res rows it reads and composites its full-res rows.
  void prepare(const HalfRes& half) override {
    const int hw = half.width;
    passes_ = {band_.prepare(
        half, "blur", [hw](int rows) { return RgbImage(hw, rows); },
        [this](RgbImage& ring, const RowRing& where, const HalfRows& in, int y0, int y1) {
          kernels_->blur_x(p_, in, ring.view(), where, y0, y1);
        },
        [this](const RgbImage& ring, const RowRing& where, const HalfRows& in, const RgbView& out,
               int out_row0, int y0,
               int y1) { kernels_->blur_y(p_, ring.view(), where, in, out, out_row0, y0, y1); })};
  }
  const std::vector<MethodPass>& passes() const override { return passes_; }
  ConstRgbView blurred() const override { return band_.blurred(); }
  const MethodPass* streamed() const override { return &band_.streamed(); }
  std::size_t working_bytes() const override { return band_.bytes(); }

 private:
  GaussianTables tables_;
  const GaussianKernels* kernels_;
  GaussParams p_{};
  BandedBlur<RgbImage> band_;  // the x half's rows
  std::vector<MethodPass> passes_;
};

}  // namespace

GaussianTables make_gaussian_tables(const MethodParams& params) {
  const MethodInfo& m = *find_method("gaussian");
  const int taps = static_cast<int>(param_value(m, params, "taps"));
  const float sigma = static_cast<float>(param_value(m, params, "sigma"));
  GaussianTables t;
  const int half = (taps - 1) / 2;
  for (int i = -half; i <= half; ++i) t.offsets.push_back(static_cast<float>(i) / half);
  t.weights = gaussian_weights(taps, sigma);
  return t;
}

const GaussianKernels& gaussian_reference_kernels() {
  static const GaussianKernels table{blur_x_rows, blur_y_rows};
  return table;
}

const MethodModule& gaussian_module() {
  static const MethodModule m{
      info(), {"blur"}, false, false, validate, make_chain_of<GaussianChain>, true};
  return m;
}

}  // namespace postfx
