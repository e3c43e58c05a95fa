#include "postfx/dof.h"

#include <hwy/targets.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "base/timing.h"
#include "method.h"
#include "passes.h"
#include "thread_pool.h"

namespace postfx {

namespace {
std::string describe_range(const ParamSpec& p) {
  std::ostringstream r;
  switch (p.kind) {
    case ParamKind::Integer: r << p.min << ".." << p.max; break;
    case ParamKind::OddInteger: r << "odd, " << p.min << ".." << p.max; break;
    case ParamKind::Number: r << "in (" << p.min << ", " << p.max << "]"; break;
    case ParamKind::Switch: r << "0 or 1"; break;
  }
  return r.str();
}
}  // namespace

std::string validate(const DofSettings& s) {
  std::ostringstream e;
  const auto& c = s.coc;
  auto finite_positive = [](float v) { return std::isfinite(v) && v > 0; };
  if (c.model == CocModelKind::ThinLens) {
    if (!finite_positive(c.lens.focal_length_mm))
      e << "focal length must be > 0 mm";
    else if (!finite_positive(c.lens.f_number) && !c.lens.is_pinhole())
      e << "f-number must be > 0";  // +inf (a pinhole) included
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
  const base::Aperture& a = c.lens.aperture;
  if (a.blades != 0 && (a.blades < 3 || a.blades > 16))
    return "aperture blades must be 0 (a circle) or 3..16";
  if (!std::isfinite(a.rotation_deg)) return "aperture rotation must be finite";
  if (!(a.ratio >= 1.0f && a.ratio <= 4.0f)) return "aperture ratio must be 1..4";
  if (!std::isfinite(c.max_coc_px) || c.max_coc_px < 0 || c.max_coc_px > 256)
    return "max CoC must be 0..256 px";
  const MethodInfo* method = find_method(s.method);
  if (!method) return "unknown method '" + s.method + "' (use " + method_names() + ")";
  for (const auto& [name, value] : s.params) {
    if (find_param(*method, name)) continue;
    std::string known;
    for (const ParamSpec& p : method->params) known += (known.empty() ? "" : ", ") + p.name;
    return method->name + " has no parameter '" + name + "' (its parameters: " + known + ")";
  }
  if (!a.is_round() && !method->shapes_aperture) {
    std::string shaping;
    for (const MethodInfo* m : methods())
      if (m->shapes_aperture) shaping += (shaping.empty() ? "" : ", ") + m->name;
    return method->name + " draws round discs only: an aperture with blades or a ratio needs " +
           (shaping.empty() ? std::string("a method that shapes its discs") : shaping);
  }
  if (std::string err = method_module(s.method).validate(s.params); !err.empty()) return err;
  for (const ParamSpec& p : method->params) {
    const double v = param_value(*method, s.params, p.name);
    const bool whole = v == std::floor(v);
    bool ok = std::isfinite(v) && v <= p.max;
    switch (p.kind) {
      case ParamKind::Integer: ok = ok && whole && v >= p.min; break;
      case ParamKind::OddInteger: ok = ok && whole && v >= p.min && std::fmod(v, 2.0) != 0; break;
      case ParamKind::Number: ok = ok && v > p.min; break;
      case ParamKind::Switch: ok = v == 0 || v == 1; break;
    }
    if (!ok) return method->name + " " + p.name + " must be " + describe_range(p);
  }
  if (s.threads < 0 || s.threads > 256) return "threads must be 0..256";
  return {};
}

float thin_lens_scale_px(const ThinLens& lens, int image_width) {
  return static_cast<float>(lens.coc_at_infinity_px(image_width));
}

namespace {
// The unclamped thin-lens CoC diameter of a depth, in pixels, by the CoC pass's formula
// (common.glsl's cocThinLensPx before its clamp); sky and bad depth as infinity.
double unclamped_coc(double scale_px, double focus_m, float depth_m) {
  if (!(depth_m > 0) || !std::isfinite(depth_m)) return std::abs(scale_px);
  return std::abs(scale_px * (1.0 - focus_m / depth_m));
}
}  // namespace

float physical_max_coc(const ThinLens& lens, ConstImageView depth) {
  const double scale = thin_lens_scale_px(lens, depth.width);
  double worst = std::abs(scale);
  for (int y = 0; y < depth.height; ++y)
    for (int x = 0; x < depth.width; ++x)
      worst = std::max(worst, unclamped_coc(scale, lens.focus_m, depth.at(x, y)));
  return static_cast<float>(std::clamp(std::ceil(worst), 1.0, 256.0));
}

std::size_t clamped_pixels(const ThinLens& lens, ConstImageView depth, float max_coc_px) {
  const double scale = thin_lens_scale_px(lens, depth.width);
  std::size_t n = 0;
  for (int y = 0; y < depth.height; ++y)
    for (int x = 0; x < depth.width; ++x)
      n += unclamped_coc(scale, lens.focus_m, depth.at(x, y)) > max_coc_px;
  return n;
}

void coc_map(const CocSettings& coc, ConstImageView depth, ImageView out) {
  if (out.width != depth.width || out.height != depth.height)
    throw std::invalid_argument("coc_map: the output must be the size of the depth image");
  reference_shared_kernels().coc(make_coc_params(coc, depth.width), depth, out, 0, depth.height);
}

DofSettings with_preset(DofSettings settings, const MethodInfo& method, const Preset& preset) {
  if (settings.method != method.name) settings.params.clear();
  settings.method = method.name;
  for (const auto& [name, value] : preset.values) settings.params[name] = value;
  return settings;
}

double PassTimes::total_ms() const {
  double t = 0;
  for (const PassTime& p : passes) t += p.ms;
  return t;
}

double PassTimes::ms(std::string_view name) const {
  for (const PassTime& p : passes)
    if (p.name == name) return p.ms;
  return 0;
}

CocParams make_coc_params(const CocSettings& c, int image_width) {
  const base::Aperture& a = c.lens.aperture;
  return {c.model == CocModelKind::ThinLens ? 0 : 1,
          thin_lens_scale_px(c.lens, image_width),
          c.lens.focus_m,
          c.focal_range_m,
          c.max_coc_px,
          a.blades,
          a.rotation_deg * (3.14159265f / 180.0f),
          a.ratio};
}

const char* to_string(Target t) {
  switch (t) {
    case Target::Best: return "best";
    case Target::Scalar: return "scalar";
    case Target::HwyScalar: return "hwy-scalar";
    case Target::Sse4: return "sse4";
    case Target::Avx2: return "avx2";
    case Target::Avx512: return "avx512";
    case Target::Neon: return "neon";
    case Target::Sve: return "sve";
    case Target::Sve2: return "sve2";
    case Target::Sve256: return "sve-256";
    case Target::Sve2_128: return "sve2-128";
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
    case Target::Neon: return HWY_NEON;
    case Target::Sve: return HWY_SVE;
    case Target::Sve2: return HWY_SVE2;
    case Target::Sve256: return HWY_SVE_256;
    case Target::Sve2_128: return HWY_SVE2_128;
    default: return 0;
  }
}

bool target_available(Target t) {
  if (t == Target::Scalar) return true;
  const std::int64_t bit = hwy_bit(t);
  return bit != 0 && simd_shared_kernels(bit) != nullptr && (simd_supported_targets() & bit) != 0;
}

using base::ms_since;

}  // namespace

std::vector<Target> available_targets() {
  std::vector<Target> out;
  for (Target t : kConcreteTargets)
    if (target_available(t)) out.push_back(t);
  return out;
}

Target best_target() {
  // Highway's own order, which its dynamic dispatch follows: a lower target bit is a better
  // target (AVX-512 before AVX2, SVE2 before SVE before NEON).
  Target best = Target::Scalar;
  for (Target t : available_targets())
    if (t != Target::Scalar && (best == Target::Scalar || hwy_bit(t) < hwy_bit(best))) best = t;
  return best;
}

struct DepthOfField::Shared {
  CocParams coc{};
  const SharedKernels* kernels = nullptr;
};

DepthOfField::DepthOfField(const DofSettings& settings) : settings_(settings) {
  if (std::string err = validate(settings); !err.empty()) throw std::invalid_argument(err);
  target_ = settings.target == Target::Best ? best_target() : settings.target;
  if (!target_available(target_))
    throw std::invalid_argument(std::string("SIMD target ") + to_string(target_) +
                                " is not available on this CPU or in this build");
  pool_ = std::make_unique<ThreadPool>(settings.threads);
  shared_ = std::make_unique<Shared>();
  const std::int64_t bit = hwy_bit(target_);
  shared_->kernels = bit == 0 ? &reference_shared_kernels() : simd_shared_kernels(bit);
  const MethodModule& module = method_module(settings.method);
  chain_ = module.make_chain(settings.params, bit);
  composites_ = module.composites;
  downsamples_ = module.downsamples;
  streams_ = module.streams;
  full_coc_ = downsamples_ || composites_;
  pass_names_ = {"coc"};
  if (!downsamples_) pass_names_.push_back("downsample");
  for (const std::string& n : module.pass_names) pass_names_.push_back(n);
  if (!composites_) pass_names_.push_back("composite");
  // A streamed chain's one time is all of its passes': say which.
  for (const std::string& n : pass_names_)
    streamed_name_ += (streamed_name_.empty() ? "" : "+") + n;
}

DepthOfField::~DepthOfField() = default;

bool DepthOfField::pass_is_shared(std::size_t index) const {
  if (index >= pass_names_.size()) return false;
  if (index == 0) return !full_coc_;  // the quarter-res CoC straight from the depth
  if (index == 1 && !downsamples_) return true;
  return index + 1 == pass_names_.size() && !composites_;
}

void DepthOfField::prepare(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
  if (width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  const int hw = (width + 1) / 2, hh = (height + 1) / 2;
  coc_ = full_coc_ ? Plane(width, height) : Plane();
  // A method that streams keeps no whole quarter-res image unless the passes run one by one.
  const bool planes = !streams_ || whole_planes_;
  half_coc_ = planes ? Plane(hw, hh) : Plane();
  half_color_ = planes ? RgbImage(hw, hh) : RgbImage();
  // The lens first: a method sizes its rolling bands by the CoC clamp.
  shared_->coc = make_coc_params(settings_.coc, width);
  bind_chain();
}

void DepthOfField::bind_chain() {
  HalfRes half{half_color_.view(), half_coc_.view(), coc_.view(), &frame_,
               &shared_->coc,      pool_->size()};
  half.width = (width_ + 1) / 2;
  half.height = (height_ + 1) / 2;
  half.shared = shared_->kernels;
  chain_->prepare(half);
}

// The passes one by one read and write whole quarter-res images, which a method that streams
// makes only now, on their first use.
void DepthOfField::make_planes() {
  if (!streams_ || whole_planes_ || width_ == 0) return;
  whole_planes_ = true;
  half_coc_ = Plane((width_ + 1) / 2, (height_ + 1) / 2);
  half_color_ = RgbImage((width_ + 1) / 2, (height_ + 1) / 2);
  bind_chain();
}

void DepthOfField::set_coc(const CocSettings& coc) {
  DofSettings next = settings_;
  next.coc = coc;
  if (std::string err = validate(next); !err.empty()) throw std::invalid_argument(err);
  settings_.coc = coc;
  if (width_ > 0) shared_->coc = make_coc_params(coc, width_);
}

std::size_t DepthOfField::working_bytes() const {
  return coc_.bytes() + half_coc_.bytes() + half_color_.bytes() + chain_->working_bytes();
}

ConstRgbView DepthOfField::blurred() const {
  return chain_->blurred();
}

void DepthOfField::pass_coc(ConstImageView depth) {
  make_planes();
  const Shared& k = *shared_;
  if (full_coc_) {
    pool_->parallel_for(height_,
                        [&](int y0, int y1) { k.kernels->coc(k.coc, depth, coc_.view(), y0, y1); });
  } else {
    const RowRing whole{0, 0, half_coc_.height()};
    pool_->parallel_for(half_coc_.height(), [&](int y0, int y1) {
      k.kernels->half_coc(k.coc, depth, half_coc_.view(), whole, y0, y1);
    });
  }
}

void DepthOfField::pass_downsample(const ConstRgbView& color) {
  if (downsamples_) throw std::logic_error("this method downsamples in its own first pass");
  make_planes();
  const Shared& k = *shared_;
  const RgbView half = half_color_.view();
  const RowRing whole{0, 0, half.height()};
  pool_->parallel_for(half.height(),
                      [&](int y0, int y1) { k.kernels->downsample(color, half, whole, y0, y1); });
}

void DepthOfField::run_method_pass(const MethodPass& p) {
  const int rows = p.rows > 0 ? p.rows : (height_ + 1) / 2;
  if (p.run_band) {
    pool_->parallel_bands(rows, pool_->size(), p.run_band);
    if (p.finish) p.finish();
  } else {
    pool_->parallel_for(rows, p.run);
  }
}

void DepthOfField::pass_blur() {
  make_planes();
  for (const MethodPass& p : chain_->passes()) run_method_pass(p);
}

void DepthOfField::pass_composite(const ConstRgbView& color, ConstImageView depth,
                                  const RgbView& out) {
  if (composites_) throw std::logic_error("this method composites in its own last pass");
  make_planes();
  const Shared& k = *shared_;
  const HalfRows blurred_view = whole_rows(blurred(), {});
  pool_->parallel_for(height_, [&](int y0, int y1) {
    k.kernels->composite(k.coc, color, depth, blurred_view, out, y0, y1);
  });
}

void DepthOfField::run_pass(std::size_t index, const FrameIo& io) {
  const std::size_t method_passes = chain_->passes().size();
  const std::size_t first = downsamples_ ? 1 : 2;  // the method's first pass
  make_planes();
  frame_ = io;
  if (index == 0)
    pass_coc(io.depth);
  else if (index == 1 && !downsamples_)
    pass_downsample(io.color);
  else if (index < first + method_passes)
    run_method_pass(chain_->passes()[index - first]);
  else if (index == first + method_passes && !composites_)
    pass_composite(io.color, io.depth, io.out);
  else
    throw std::out_of_range("DepthOfField::run_pass: no pass " + std::to_string(index));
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
  const FrameIo io{color, depth, out};
  if (streams_) {
    const auto t0 = std::chrono::steady_clock::now();
    frame_ = io;
    run_method_pass(*chain_->streamed());
    t.passes.push_back({streamed_name_, ms_since(t0)});
    if (times) *times = std::move(t);
    return;
  }
  for (std::size_t i = 0; i < pass_names_.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    run_pass(i, io);
    t.passes.push_back({pass_names_[i], ms_since(t0)});
  }
  if (times) *times = std::move(t);
}

}  // namespace postfx
