// The GL path of postfx: the same passes, built from the same GLSL sources as the scalar
// reference (postfx/shaders/<pass>.glsl), as GL 4.5 compute shaders on float textures.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "postfx/dof.h"
#include "postfx/image.h"

namespace postfx_gl {

// Needs a current GL 4.5 core context (glpath::Context) for its whole life, on the thread
// that made it current. settings.target and settings.threads do not apply here.
class GlDepthOfField {
 public:
  // Throws std::invalid_argument on bad settings, glpath::GlError when a shader does not build.
  explicit GlDepthOfField(const postfx::DofSettings& settings);
  ~GlDepthOfField();
  GlDepthOfField(const GlDepthOfField&) = delete;
  GlDepthOfField& operator=(const GlDepthOfField&) = delete;

  const postfx::DofSettings& settings() const { return settings_; }
  // The passes in order, as DepthOfField names them: "coc", "downsample", the method's,
  // "composite".
  const std::vector<std::string>& pass_names() const;
  void set_coc(const postfx::CocSettings& coc);

  // upload(), run_passes(), download(). gpu_times: each pass's GPU time (timer queries), by
  // the names of pass_names().
  void apply(const postfx::ConstRgbView& color, postfx::ConstImageView depth,
             const postfx::RgbView& out, postfx::PassTimes* gpu_times = nullptr);

  // The steps of apply, apart, so a benchmark can time the passes alone.
  void upload(const postfx::ConstRgbView& color, postfx::ConstImageView depth);
  // Instead of upload(): read the frame from textures already on the GPU (a GL renderer's
  // output), with no copy. color: linear HDR in rgb, sampled; depth: metres in r (R32F). They
  // must stay alive and unchanged until run_passes() has returned.
  void use_textures(unsigned color_texture, unsigned depth_texture, int width, int height);
  void run_passes(postfx::PassTimes* gpu_times = nullptr);
  void download(const postfx::RgbView& out);

  // Intermediates of the last run_passes(), read back (tests): the full-res CoC, the
  // quarter-res colour and CoC, the blur's quarter-res output.
  void read_coc(const postfx::ImageView& out);
  void read_half(const postfx::RgbView& color, const postfx::ImageView& coc);
  void read_blurred(const postfx::RgbView& out);

 private:
  void upload_coc_params();
  void resize(int width, int height);
  postfx::DofSettings settings_;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace postfx_gl
