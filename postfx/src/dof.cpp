#include "postfx/dof.h"

#include <hwy/targets.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pass_tables.h"
#include "passes.h"
#include "thread_pool.h"

namespace postfx {

std::string validate(const DofSettings& s) {
  std::ostringstream e;
  const auto& c = s.coc;
  auto finite_positive = [](float v) { return std::isfinite(v) && v > 0; };
  if (c.model == CocModelKind::ThinLens) {
    if (!finite_positive(c.lens.focal_length_mm))
      e << "focal length must be > 0 mm";
    else if (!finite_positive(c.lens.f_number))
      e << "f-number must be > 0";
    else if (!finite_positive(c.lens.sensor_width_mm))
      e << "sensor width must be > 0 mm";
    else if (!std::isfinite(c.lens.focus_m) || c.lens.focus_m * 1000.0f <= c.lens.focal_length_mm)
      e << "focus distance (" << c.lens.focus_m << " m) must be beyond the focal length ("
        << c.lens.focal_length_mm << " mm)";
  } else {
    if (!finite_positive(c.focal_range_m))
      e << "focal range must be > 0 m";
    else if (!std::isfinite(c.lens.focus_m) || c.lens.focus_m < 0)
      e << "focus distance must be >= 0 m";
  }
  if (!e.str().empty()) return e.str();
  if (!std::isfinite(c.max_coc_px) || c.max_coc_px < 0 || c.max_coc_px > 256)
    return "max CoC must be 0..256 px";
  if (s.circular_components < 1 || s.circular_components > 6) return "components must be 1..6";
  if (s.circular_radius < 1 || s.circular_radius > (kMaxTaps - 1) / 2)
    return "radius must be 1..64 taps";
  if (s.poisson_points < 12 || s.poisson_points > 64) return "Poisson points must be 12..64";
  if (s.gaussian_taps < 3 || s.gaussian_taps > 63 || s.gaussian_taps % 2 == 0)
    return "Gaussian taps must be odd, 3..63";
  if (!std::isfinite(s.gaussian_sigma) || s.gaussian_sigma <= 0.05f || s.gaussian_sigma > 4.0f)
    return "Gaussian sigma must be in (0.05, 4] CoC radii";
  if (s.threads < 0 || s.threads > 256) return "threads must be 0..256";
  return {};
}

float thin_lens_scale_px(const ThinLens& lens, int image_width) {
  const double f = lens.focal_length_mm * 1e-3, aperture = f / lens.f_number, s1 = lens.focus_m;
  const double coc_at_infinity_m = aperture * f / (s1 - f);
  return static_cast<float>(coc_at_infinity_m / (lens.sensor_width_mm * 1e-3) * image_width);
}

const char* to_string(Method m) {
  switch (m) {
    case Method::Poisson: return "poisson";
    case Method::Gaussian: return "gaussian";
    case Method::Circular: return "circular";
  }
  return "?";
}

const char* to_string(Target t) {
  switch (t) {
    case Target::Best: return "best";
    case Target::Scalar: return "scalar";
    case Target::HwyScalar: return "hwy-scalar";
    case Target::Sse4: return "sse4";
    case Target::Avx2: return "avx2";
    case Target::Avx512: return "avx512";
  }
  return "?";
}

namespace {

std::int64_t hwy_bit(Target t) {
  switch (t) {
    case Target::HwyScalar: return HWY_SCALAR;
    case Target::Sse4: return HWY_SSE4;
    case Target::Avx2: return HWY_AVX2;
    case Target::Avx512: return HWY_AVX3;
    default: return 0;
  }
}

bool target_available(Target t) {
  if (t == Target::Scalar) return true;
  const std::int64_t bit = hwy_bit(t);
  return bit != 0 && simd_passes(bit) != nullptr && (simd_supported_targets() & bit) != 0;
}

const PassKernels& kernels_for(Target t) {
  return t == Target::Scalar ? reference_passes() : *simd_passes(hwy_bit(t));
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<Target> available_targets() {
  std::vector<Target> out;
  for (Target t : {Target::Scalar, Target::HwyScalar, Target::Sse4, Target::Avx2, Target::Avx512})
    if (target_available(t)) out.push_back(t);
  return out;
}

Target best_target() {
  for (Target t : {Target::Avx512, Target::Avx2, Target::Sse4, Target::HwyScalar})
    if (target_available(t)) return t;
  return Target::Scalar;
}

// Kernel tables in the form the passes take; the pointers in the params point into tables,
// which the GL path builds the same way (pass_tables.h).
struct DepthOfField::Kernels {
  CocParams coc{};
  PassTables tables;
  PoissonParams poisson{};
  GaussParams gauss{};
  CircularParams circ{};
  const PassKernels* passes = nullptr;
};

DepthOfField::DepthOfField(const DofSettings& settings) : settings_(settings) {
  if (std::string err = validate(settings); !err.empty()) throw std::invalid_argument(err);
  target_ = settings.target == Target::Best ? best_target() : settings.target;
  if (!target_available(target_))
    throw std::invalid_argument(std::string("SIMD target ") + to_string(target_) +
                                " is not available on this CPU or in this build");
  pool_ = std::make_unique<ThreadPool>(settings.threads);
  kernels_ = std::make_unique<Kernels>();
  Kernels& k = *kernels_;
  k.passes = &kernels_for(target_);

  k.tables = make_pass_tables(settings);
  PassTables& t = k.tables;
  switch (settings.method) {
    case Method::Poisson:
      k.poisson = {settings.poisson_points, t.poisson_x.data(), t.poisson_y.data(),
                   t.poisson_length.data(), settings.poisson_depth_aware};
      break;
    case Method::Gaussian:
      k.gauss = {settings.gaussian_taps, t.gauss_offsets.data(), t.gauss_weights.data()};
      break;
    case Method::Circular:
      k.circ.components = t.circ_components;
      k.circ.taps = static_cast<int>(t.circ_offsets.size());
      k.circ.offsets = t.circ_offsets.data();
      for (int c = 0; c < k.circ.components; ++c) {
        k.circ.x_re[c] = t.circ_x_re[c].data();
        k.circ.x_im[c] = t.circ_x_im[c].data();
        k.circ.y_re[c] = t.circ_y_re[c].data();
        k.circ.y_im[c] = t.circ_y_im[c].data();
      }
      break;
  }
}

DepthOfField::~DepthOfField() = default;

void DepthOfField::prepare(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
  if (width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  const int hw = (width + 1) / 2, hh = (height + 1) / 2;
  coc_ = Plane(width, height);
  half_coc_ = Plane(hw, hh);
  half_color_ = RgbImage(hw, hh);
  // The separable blurs are done with the quarter-res colour once their first pass has run,
  // so their second pass writes over it; only Poisson, which reads and writes in one pass,
  // needs its own output image.
  blurred_ = settings_.method == Method::Poisson ? RgbImage(hw, hh) : RgbImage();
  gauss_tmp_ = RgbImage();
  circ_tmp_.clear();
  if (settings_.method == Method::Gaussian) gauss_tmp_ = RgbImage(hw, hh);
  if (settings_.method == Method::Circular) {
    const int planes = 6 * settings_.circular_components;
    if (kernels_->passes->circular_blocked) {
      circ_tmp_.emplace_back(planes * static_cast<int>(half_coc_.stride()), hh);
    } else {
      for (int i = 0; i < planes; ++i) circ_tmp_.emplace_back(hw, hh);
    }
  }
  kernels_->coc = make_coc_params(settings_.coc, width);
}

void DepthOfField::set_coc(const CocSettings& coc) {
  DofSettings next = settings_;
  next.coc = coc;
  if (std::string err = validate(next); !err.empty()) throw std::invalid_argument(err);
  settings_.coc = coc;
  if (width_ > 0) kernels_->coc = make_coc_params(coc, width_);
}

std::size_t DepthOfField::working_bytes() const {
  std::size_t b = coc_.bytes() + half_coc_.bytes() + half_color_.bytes() + blurred_.bytes() +
                  gauss_tmp_.bytes();
  for (const Plane& p : circ_tmp_) b += p.bytes();
  return b;
}

RgbView DepthOfField::blur_output() {
  return settings_.method == Method::Poisson ? blurred_.view() : half_color_.view();
}

ConstRgbView DepthOfField::blurred() const {
  return settings_.method == Method::Poisson ? blurred_.view() : half_color_.view();
}

CircularTemp DepthOfField::circular_temp() {
  CircularTemp t;
  if (kernels_->passes->circular_blocked) {
    t.blocked = circ_tmp_.at(0).view();
  } else {
    for (Plane& p : circ_tmp_) t.planes.push_back(p.view());
  }
  return t;
}

void DepthOfField::pass_coc(ConstImageView depth) {
  const auto& k = *kernels_;
  pool_->parallel_for(height_,
                      [&](int y0, int y1) { k.passes->coc(k.coc, depth, coc_.view(), y0, y1); });
}

void DepthOfField::pass_downsample(const ConstRgbView& color) {
  const auto& k = *kernels_;
  const RgbView half = half_color_.view();
  pool_->parallel_for(half_coc_.height(), [&](int y0, int y1) {
    k.passes->downsample(color, coc_.view(), half, half_coc_.view(), y0, y1);
  });
}

void DepthOfField::pass_blur_x() {
  const auto& k = *kernels_;
  const ConstRgbView in = half_color_.view();
  const int rows = half_coc_.height();
  switch (settings_.method) {
    case Method::Poisson: {
      const RgbView out = blur_output();
      pool_->parallel_for(rows, [&](int y0, int y1) {
        k.passes->poisson(k.poisson, in, half_coc_.view(), out, y0, y1);
      });
      break;
    }
    case Method::Gaussian: {
      const RgbView out = gauss_tmp_.view();
      pool_->parallel_for(rows, [&](int y0, int y1) {
        k.passes->gauss_x(k.gauss, in, half_coc_.view(), out, y0, y1);
      });
      break;
    }
    case Method::Circular: {
      const CircularTemp out = circular_temp();
      pool_->parallel_for(rows, [&](int y0, int y1) {
        k.passes->circ_x(k.circ, in, half_coc_.view(), out, y0, y1);
      });
      break;
    }
  }
}

void DepthOfField::pass_blur_y() {
  const auto& k = *kernels_;
  const int rows = half_coc_.height();
  const RgbView out = blur_output();
  if (settings_.method == Method::Gaussian) {
    const ConstRgbView in = gauss_tmp_.view();
    pool_->parallel_for(rows, [&](int y0, int y1) {
      k.passes->gauss_y(k.gauss, in, half_coc_.view(), out, y0, y1);
    });
  } else if (settings_.method == Method::Circular) {
    const CircularTemp in = circular_temp();
    pool_->parallel_for(
        rows, [&](int y0, int y1) { k.passes->circ_y(k.circ, in, half_coc_.view(), out, y0, y1); });
  }
}

void DepthOfField::pass_composite(const ConstRgbView& color, const RgbView& out) {
  const auto& k = *kernels_;
  const ConstRgbView blurred_view = blurred();
  pool_->parallel_for(height_, [&](int y0, int y1) {
    k.passes->composite(color, coc_.view(), blurred_view, out, y0, y1);
  });
}

void DepthOfField::apply(const ConstRgbView& color, ConstImageView depth, const RgbView& out,
                         PassTimes* times) {
  const int w = color.width(), h = color.height();
  for (int ch = 0; ch < 3; ++ch)
    if (color.c[ch].width != w || color.c[ch].height != h || out.c[ch].width != w ||
        out.c[ch].height != h)
      throw std::invalid_argument("colour and output planes must all be the same size");
  if (depth.width != w || depth.height != h)
    throw std::invalid_argument("depth must be the size of the colour image");
  prepare(w, h);
  PassTimes t;
  auto t0 = std::chrono::steady_clock::now();
  pass_coc(depth);
  t.coc_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  pass_downsample(color);
  t.downsample_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  pass_blur_x();
  t.blur_x_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  pass_blur_y();
  t.blur_y_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  pass_composite(color, out);
  t.composite_ms = ms_since(t0);
  if (times) *times = t;
}

}  // namespace postfx
