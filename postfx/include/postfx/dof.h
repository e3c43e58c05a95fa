// Depth of field on any linear HDR colour + depth pair: the public API of postfx.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "postfx/image.h"

namespace postfx {

enum class Method { Poisson, Gaussian, Circular };
enum class CocModelKind { ThinLens, FocalRange };

// Which implementation runs the passes. Scalar is the reference path built from the shared
// shader source; the others are Highway SIMD targets (HwyScalar is Highway's portable one-lane
// fallback).
enum class Target { Best, Scalar, HwyScalar, Sse4, Avx2, Avx512 };

struct ThinLens {
  float focal_length_mm = 50.0f;
  float f_number = 2.0f;
  float focus_m = 5.0f;
  float sensor_width_mm = 36.0f;  // Blender's default (full frame)
};

struct CocSettings {
  CocModelKind model = CocModelKind::ThinLens;
  ThinLens lens;
  float focal_range_m = 5.0f;  // artist model: distance from the focus plane to full blur
  float max_coc_px = 32.0f;    // CoC diameter clamp, full-res pixels
};

struct DofSettings {
  CocSettings coc;
  Method method = Method::Circular;
  int circular_components = 2;  // 1..6
  int circular_radius = 8;      // taps either side of the centre: 2 * radius + 1 taps
  int poisson_points = 32;      // 12..64
  bool poisson_depth_aware = true;
  int gaussian_taps = 13;       // odd, 3..63
  float gaussian_sigma = 0.5f;  // in units of the CoC radius
  Target target = Target::Best;
  int threads = 0;  // 0: one per hardware thread
};

// Empty when the settings are usable, else one sentence saying what is wrong.
std::string validate(const DofSettings& settings);

// CoC of a point at infinity for the thin lens, full-res pixels, for an image this wide.
float thin_lens_scale_px(const ThinLens& lens, int image_width);

struct PassTimes {
  double coc_ms = 0, downsample_ms = 0, blur_x_ms = 0, blur_y_ms = 0, composite_ms = 0;
  double total_ms() const { return coc_ms + downsample_ms + blur_x_ms + blur_y_ms + composite_ms; }
};

const char* to_string(Method m);
const char* to_string(Target t);
// Targets this build compiled and this CPU runs (Scalar always; Best excluded).
std::vector<Target> available_targets();
// The concrete target Best resolves to here.
Target best_target();

class ThreadPool;
struct CircularTemp;

// The whole chain: CoC, quarter-res downsample, blur, composite. Buffers are kept between
// frames of the same size. Not safe to call from two threads at once.
class DepthOfField {
 public:
  // Throws std::invalid_argument with validate()'s message on bad settings, or when the
  // requested target is not available on this machine.
  explicit DepthOfField(const DofSettings& settings);
  ~DepthOfField();
  DepthOfField(const DepthOfField&) = delete;
  DepthOfField& operator=(const DepthOfField&) = delete;

  const DofSettings& settings() const { return settings_; }
  // Changes the lens (focus, aperture, focal length, clamp) without rebuilding buffers or
  // kernels: a game pulls focus every frame. Throws std::invalid_argument like the constructor.
  void set_coc(const CocSettings& coc);
  Target target() const { return target_; }  // resolved, never Best

  // out must not alias color. depth is in metres along the view axis (+inf for sky).
  void apply(const ConstRgbView& color, ConstImageView depth, const RgbView& out,
             PassTimes* times = nullptr);

  // The passes one by one, for tests and benchmarks, in this order (the separable blurs'
  // second pass overwrites the quarter-res colour). Each uses the buffers of the last prepare().
  void prepare(int width, int height);
  void pass_coc(ConstImageView depth);
  void pass_downsample(const ConstRgbView& color);
  void pass_blur_x();  // Poisson does all its work here
  void pass_blur_y();  // no-op for Poisson
  void pass_composite(const ConstRgbView& color, const RgbView& out);

  // Intermediates, valid after the passes that fill them.
  ConstImageView coc() const { return coc_.view(); }
  ConstImageView half_coc() const { return half_coc_.view(); }
  ConstRgbView half_color() const { return half_color_.view(); }
  // The blur's quarter-res output. Gaussian and circular write it over half_color(), which
  // their first pass has finished with; only Poisson keeps a separate image.
  ConstRgbView blurred() const;

  // Bytes of the buffers this method allocated for the current size (full-res CoC included).
  std::size_t working_bytes() const;

 private:
  DofSettings settings_;
  Target target_;
  std::unique_ptr<ThreadPool> pool_;
  struct Kernels;
  std::unique_ptr<Kernels> kernels_;
  int width_ = 0, height_ = 0;
  Plane coc_, half_coc_;
  RgbImage half_color_, blurred_;
  RgbImage gauss_tmp_;           // Gaussian x pass
  std::vector<Plane> circ_tmp_;  // circular x pass: (re, im) x component x channel
  CircularTemp circular_temp();
  RgbView blur_output();
};

}  // namespace postfx
