// The circular method's module: its registry entry, tables, reference rows and CPU chain.
#include "circular.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "banded_blur.h"
#include "method.h"
#include "postfx/kernels.h"

namespace postfx {
namespace {

void blur_x_rows(const CircularParams& p, const HalfRows& half, const CircularTemp& out,
                 const RowRing& ring, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half.width(); ++x) ref::circ_x(p, half, out.planes.data(), ring, x, y);
}

void blur_y_rows(const CircularParams& p, const CircularTemp& in, const RowRing& ring,
                 const HalfRows& half, const RgbView& out, int out_row0, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half.width(); ++x)
      ref::circ_y(p, in.planes.data(), ring, half, out, out_row0, x, y);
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
  // One pass, the x and y halves in a rolling band per thread (banded_blur.h): the x half's
  // 6C values a pixel are kept for a few rows, not for the whole image; streamed, the band also
  // makes the quarter-res rows it reads and composites its full-res rows.
  void prepare(const HalfRes& half) override {
    const int hw = half.width, planes = 6 * p_.components;
    // A blocked row holds 6C padded quarter-res rows (a Plane's stride: whole vectors).
    const int blocked_width =
        planes * ((hw + kRowAlignFloats - 1) / kRowAlignFloats * kRowAlignFloats);
    passes_ = {band_.prepare(
        half, "blur",
        [this, hw, planes, blocked_width](int rows) {
          Ring r;
          if (blocked_) {
            r.planes.emplace_back(blocked_width, rows);
            r.temp.blocked = r.planes[0].view();
          } else {
            for (int i = 0; i < planes; ++i) r.planes.emplace_back(hw, rows);
            for (Plane& p : r.planes) r.temp.planes.push_back(p.view());
          }
          return r;
        },
        [this](const Ring& r, const RowRing& where, const HalfRows& in, int y0, int y1) {
          kernels_->blur_x(p_, in, r.temp, where, y0, y1);
        },
        [this](const Ring& r, const RowRing& where, const HalfRows& in, const RgbView& out,
               int out_row0, int y0,
               int y1) { kernels_->blur_y(p_, r.temp, where, in, out, out_row0, y0, y1); })};
  }
  const std::vector<MethodPass>& passes() const override { return passes_; }
  ConstRgbView blurred() const override { return band_.blurred(); }
  const MethodPass* streamed() const override { return &band_.streamed(); }
  std::size_t working_bytes() const override { return band_.bytes(); }

 private:
  struct Ring {  // the x half's rows: (re, im) x component x channel
    std::vector<Plane> planes;
    CircularTemp temp;
    std::size_t bytes() const {
      std::size_t b = 0;
      for (const Plane& p : planes) b += p.bytes();
      return b;
    }
  };

  CircularTables tables_;
  const CircularKernels* kernels_;
  bool blocked_;  // which CircularTemp layout the kernels use: SIMD blocked, reference planar
  CircularParams p_{};
  BandedBlur<Ring> band_;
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
  static const MethodModule m{
      info(), {"blur"}, false, false, validate, make_chain_of<CircularChain>, true};
  return m;
}

}  // namespace postfx
