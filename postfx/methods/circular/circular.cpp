// The circular method's module: its registry entry, tables, reference rows and CPU chain.
#include "circular.h"

#include <cmath>
#include <memory>

#include "method.h"
#include "postfx/kernels.h"

namespace postfx {
namespace {

void blur_x_rows(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
                 const CircularTemp& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::circ_x(p, in, coc, out.planes.data(), x, y);
}

void blur_y_rows(const CircularParams& p, const CircularTemp& in, ConstImageView coc,
                 const RgbView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x) ref::circ_y(p, in.planes.data(), coc, out, x, y);
}

MethodInfo info() {
  MethodInfo m;
  m.name = "circular";
  m.summary = "circular separable complex kernels, an x and a y pass (the seed's method 3)";
  m.params = {
      {"components", ParamKind::Integer, 1, 6, 2, "kernel components, 1..6"},
      {"radius", ParamKind::Integer, 1, (kMaxTaps - 1) / 2, 8,
       "taps either side of the centre, 1..64 (2N+1 taps per pass)"},
  };
  for (int c = 1; c <= 6; ++c)
    m.presets.push_back(
        {"circular" + std::to_string(c), c == 2 ? "medium" : "", {{"components", c}}});
  m.presets.push_back({"circular2-r5", "low", {{"components", 2}, {"radius", 5}}});
  m.presets.push_back({"circular2-r12", "high", {{"components", 2}, {"radius", 12}}});
  return m;
}

std::string validate(const MethodParams& params) {
  const MethodInfo& m = *find_method("circular");
  const double c = param_value(m, params, "components");
  const double r = param_value(m, params, "radius");
  if (!(c >= 1 && c <= 6) || c != std::floor(c)) return "components must be 1..6";
  if (!(r >= 1 && r <= (kMaxTaps - 1) / 2) || r != std::floor(r))
    return "radius must be 1..64 taps";
  return {};
}

class CircularChain final : public MethodChain {
 public:
  CircularChain(const MethodParams& params, std::int64_t target)
      : tables_(make_circular_tables(params)),
        kernels_(target == 0 ? &circular_reference_kernels() : circular_simd_kernels(target)),
        blocked_(target != 0) {
    const CircularTables& t = tables_;
    p_.components = t.components;
    p_.taps = static_cast<int>(t.offsets.size());
    p_.offsets = t.offsets.data();
    for (int c = 0; c < t.components; ++c) {
      p_.x_re[c] = t.x_re[c].data();
      p_.x_im[c] = t.x_im[c].data();
      p_.y_re[c] = t.y_re[c].data();
      p_.y_im[c] = t.y_im[c].data();
    }
  }
  void prepare(const HalfRes& half) override {
    const int hw = half.color.width(), hh = half.color.height();
    const int planes = 6 * p_.components;
    if (hw != width_ || hh != height_) {
      width_ = hw;
      height_ = hh;
      tmp_.clear();
      if (blocked_) {
        tmp_.emplace_back(planes * static_cast<int>(half.coc.stride), hh);
      } else {
        for (int i = 0; i < planes; ++i) tmp_.emplace_back(hw, hh);
      }
    }
    temp_ = CircularTemp();
    if (blocked_) {
      temp_.blocked = tmp_.at(0).view();
    } else {
      for (Plane& p : tmp_) temp_.planes.push_back(p.view());
    }
    // The y pass writes over the quarter-res colour, which the x pass has finished with.
    out_ = half.color;
    passes_ = {{"blur x",
                [this, half](int y0, int y1) {
                  kernels_->blur_x(p_, half.color, half.coc, temp_, y0, y1);
                }},
               {"blur y", [this, half](int y0, int y1) {
                  kernels_->blur_y(p_, temp_, half.coc, half.color, y0, y1);
                }}};
  }
  const std::vector<MethodPass>& passes() const override { return passes_; }
  ConstRgbView blurred() const override { return out_; }
  std::size_t working_bytes() const override {
    std::size_t b = 0;
    for (const Plane& p : tmp_) b += p.bytes();
    return b;
  }

 private:
  CircularTables tables_;
  const CircularKernels* kernels_;
  bool blocked_;  // which CircularTemp layout the kernels use: SIMD blocked, reference planar
  CircularParams p_{};
  int width_ = 0, height_ = 0;
  std::vector<Plane> tmp_;  // the x pass's output: (re, im) x component x channel
  CircularTemp temp_;
  RgbView out_;
  std::vector<MethodPass> passes_;
};

}  // namespace

CircularTables make_circular_tables(const MethodParams& params) {
  const MethodInfo& m = *find_method("circular");
  const int components = static_cast<int>(param_value(m, params, "components"));
  const int r = static_cast<int>(param_value(m, params, "radius"));
  const CircularKernel k = make_circular_kernel(components, r);
  CircularTables t;
  t.components = components;
  for (int i = -r; i <= r; ++i) t.offsets.push_back(static_cast<float>(i) / r);
  t.x_re.resize(k.components);
  t.x_im.resize(k.components);
  for (int c = 0; c < k.components; ++c)
    for (auto w : k.weights[c]) {
      t.x_re[c].push_back(w.real());
      t.x_im[c].push_back(w.imag());
    }
  t.y_re = k.y_weight_re;
  t.y_im = k.y_weight_im;
  return t;
}

const CircularKernels& circular_reference_kernels() {
  static const CircularKernels table{blur_x_rows, blur_y_rows};
  return table;
}

const MethodModule& circular_module() {
  static const MethodModule m{info(),   {"blur x", "blur y"},        false, false,
                              validate, make_chain_of<CircularChain>};
  return m;
}

}  // namespace postfx
