// Depth of field on any linear HDR colour + depth pair: the public API of postfx.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/export.h"
#include "base/lens.h"
#include "postfx/image.h"
#include "postfx/methods.h"

namespace postfx {

enum class CocModelKind { ThinLens, FocalRange };

// Which implementation runs the passes. Scalar is the reference path built from the shared
// shader source; the others are Highway SIMD targets (HwyScalar is Highway's portable one-lane
// fallback, compiled where it is the baseline, as on x86-64; Sse4, Avx2 and Avx512 are x86's;
// Neon and the SVE ones aarch64's, where Sve256 and Sve2_128 are Highway's versions for those
// fixed vector widths).
enum class Target {
  Best,
  Scalar,
  HwyScalar,
  Sse4,
  Avx2,
  Avx512,
  Neon,
  Sve,
  Sve2,
  Sve256,
  Sve2_128
};
// Every target Best can resolve to, on any machine: available_targets() is those this build
// compiled and this CPU runs.
inline constexpr Target kConcreteTargets[] = {
    Target::Scalar, Target::HwyScalar, Target::Sse4, Target::Avx2,   Target::Avx512,
    Target::Neon,   Target::Sve,       Target::Sve2, Target::Sve256, Target::Sve2_128};

using base::ThinLens;  // the lens the ground truth and the evaluation use too

struct CocSettings {
  CocModelKind model = CocModelKind::ThinLens;
  ThinLens lens;
  float focal_range_m = 5.0f;  // artist model: distance from the focus plane to full blur
  float max_coc_px = 32.0f;    // CoC diameter clamp, full-res pixels
};

struct DofSettings {
  CocSettings coc;
  std::string method = default_method().name;  // a name from methods()
  MethodParams params;  // that method's quality parameters; missing ones take their defaults
  Target target = Target::Best;
  int threads = 0;  // 0: one per hardware thread
};

// Empty when the settings are usable, else one sentence saying what is wrong.
BOKEH_API std::string validate(const DofSettings& settings);

// CoC of a point at infinity for the thin lens, full-res pixels, for an image this wide
// (ThinLens::coc_at_infinity_px as a float: the CoC pass's scale).
BOKEH_API float thin_lens_scale_px(const ThinLens& lens, int image_width);

// The CoC clamp a thin lens needs for this depth image: the largest |CoC| (full-res px) of
// any pixel, sky (and bad depth) counting as infinity, rounded up, at most the 256 px that
// validate() allows. A clamp below it cuts the blur of what is nearest or farthest.
BOKEH_API float physical_max_coc(const ThinLens& lens, ConstImageView depth);
// How many pixels of this depth image a clamp of max_coc_px cuts (their |CoC| exceeds it).
BOKEH_API std::size_t clamped_pixels(const ThinLens& lens, ConstImageView depth, float max_coc_px);

// The signed CoC (full-res px, near < 0 < far) of every pixel of depth into out (the same size),
// as the chain's CoC pass computes it (the scalar reference). The chain keeps no full-res CoC
// for most methods (DepthOfField::coc()); this makes one for a debug view or a test.
BOKEH_API void coc_map(const CocSettings& coc, ConstImageView depth, ImageView out);

// The settings with a preset's values applied over their parameters (the method is set too).
BOKEH_API DofSettings with_preset(DofSettings settings, const MethodInfo& method,
                                  const Preset& preset);

// Each pass's time, in the order the passes ran; which passes there are depends on the method.
struct PassTime {
  std::string name;
  double ms = 0;
};
struct BOKEH_API PassTimes {
  std::vector<PassTime> passes;
  double total_ms() const;
  double ms(std::string_view name) const;  // 0 when no pass has this name
};

BOKEH_API const char* to_string(Target t);
// Targets this build compiled and this CPU runs (Scalar always; Best excluded).
BOKEH_API std::vector<Target> available_targets();
// The concrete target Best resolves to here.
BOKEH_API Target best_target();

class ThreadPool;
class MethodChain;
struct MethodPass;

// The whole chain: CoC, quarter-res downsample, blur, composite. Buffers are kept between
// frames of the same size. Not safe to call from two threads at once.
class BOKEH_API DepthOfField {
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

  // out must not alias color. depth is in metres along the view axis (+inf for sky). For a
  // method that streams (all but layered), the whole chain runs as one pass in rolling bands of
  // rows, which keeps no whole quarter-res image, and `times` holds that one pass, named after
  // the passes it runs ("coc+downsample+blur+composite");
  // the passes one by one (below) give the same output to the bit.
  void apply(const ConstRgbView& color, ConstImageView depth, const RgbView& out,
             PassTimes* times = nullptr);

  // The passes one by one, for tests and benchmarks: "coc", "downsample", the method's own
  // passes, "composite". Each uses the buffers of the last prepare() (a method that streams
  // makes its whole quarter-res images on their first use, then keeps them). The CoC pass makes the
  // full-res CoC for a method that downsamples or composites itself, else the quarter-res
  // CoC straight from the depth; the shared composite takes each pixel's CoC from the depth.
  struct FrameIo {
    ConstRgbView color;
    ConstImageView depth;
    RgbView out;
  };
  void prepare(int width, int height);
  const std::vector<std::string>& pass_names() const { return pass_names_; }
  // Whether pass `index` is a shared pass doing what it does for every method that uses it:
  // "coc", "downsample" and "composite", unless the method makes its own downsample or
  // composite under those names (and then reads a full-res CoC, which its "coc" makes).
  bool pass_is_shared(std::size_t index) const;
  void run_pass(std::size_t index, const FrameIo& io);
  // The shared passes by name, and the method's passes all together (pass_downsample and
  // pass_composite throw for a method that does that in its own passes: run_pass runs every
  // method alike).
  void pass_coc(ConstImageView depth);
  void pass_downsample(const ConstRgbView& color);
  void pass_blur();
  void pass_composite(const ConstRgbView& color, ConstImageView depth, const RgbView& out);

  // Intermediates, valid after the passes that fill them, when run one by one (apply() of a
  // method that streams fills none). coc() is empty (0 x 0) for a method that reads no full-res
  // CoC (all but those that downsample and composite themselves): coc_map() gives the same
  // values.
  ConstImageView coc() const { return coc_.view(); }
  ConstImageView half_coc() const { return half_coc_.view(); }
  ConstRgbView half_color() const { return half_color_.view(); }
  // The blur's quarter-res output (some methods write it over half_color(), which their first
  // pass has finished with).
  ConstRgbView blurred() const;

  // Bytes of the buffers this method allocated for the current size and thread count (a
  // full-res CoC included where the method keeps one). Rolling bands grow with the CoC clamp.
  std::size_t working_bytes() const;

 private:
  DofSettings settings_;
  Target target_;
  std::unique_ptr<ThreadPool> pool_;
  struct Shared;
  std::unique_ptr<Shared> shared_;
  std::unique_ptr<MethodChain> chain_;
  std::vector<std::string> pass_names_;
  std::string streamed_name_;  // apply()'s one time for a method that streams
  bool downsamples_ = false;   // the method's first pass makes the quarter-res images
  bool composites_ = false;    // the method's last pass writes the output
  bool full_coc_ = false;      // the method reads the full-res CoC (downsamples or composites)
  bool streams_ = false;       // apply() runs the method's streamed pass
  bool whole_planes_ = false;  // a method that streams has run its passes one by one
  FrameIo frame_;              // the frame run_pass() is working on
  void run_method_pass(const MethodPass& p);
  void bind_chain();   // binds the chain to the current buffers
  void make_planes();  // the whole quarter-res images, for the passes one by one
  int width_ = 0, height_ = 0;
  Plane coc_, half_coc_;
  RgbImage half_color_;
};

}  // namespace postfx
