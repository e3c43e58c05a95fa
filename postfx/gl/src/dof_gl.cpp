#include "postfx_gl/dof_gl.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "circular_x.comp.h"
#include "circular_y.comp.h"
#include "coc.comp.h"
#include "composite.comp.h"
#include "downsample.comp.h"
#include "gaussian.comp.h"
#include "glpath/context.h"
#include "glpath/gl.h"
#include "pass_tables.h"
#include "poisson.comp.h"

namespace postfx_gl {

using glpath::set_uniform;

namespace {

constexpr int kGroup = 8;  // the shaders' local_size_x and local_size_y

enum Pass { kCoc, kDownsample, kBlurX, kBlurY, kComposite, kPassCount };

void dispatch(int width, int height) {
  glDispatchCompute(static_cast<GLuint>((width + kGroup - 1) / kGroup),
                    static_cast<GLuint>((height + kGroup - 1) / kGroup), 1);
  // The next pass reads this one's image through samplers.
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

void bind_output(GLuint texture, GLenum format, bool layered = false) {
  glBindImageTexture(0, texture, 0, layered ? GL_TRUE : GL_FALSE, 0, GL_WRITE_ONLY, format);
}

// Reads an RGBA32F texture into planes: rgb, and a into `alpha` when given.
void read_rgba(GLuint texture, int w, int h, std::vector<float>& staging,
               const postfx::RgbView* rgb, const postfx::ImageView* alpha) {
  staging.resize(static_cast<std::size_t>(w) * h * 4);
  glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(staging.size() * 4),
                    staging.data());
  glpath::check_errors("reading an RGBA texture back");
  for (int y = 0; y < h; ++y) {
    const float* src = staging.data() + static_cast<std::size_t>(y) * w * 4;
    for (int x = 0; x < w; ++x) {
      if (rgb)
        for (int ch = 0; ch < 3; ++ch) rgb->c[ch].at(x, y) = src[4 * x + ch];
      if (alpha) alpha->at(x, y) = src[4 * x + 3];
    }
  }
}

void check_size(const postfx::RgbView& v, int w, int h, const char* what) {
  for (int ch = 0; ch < 3; ++ch)
    if (v.c[ch].width != w || v.c[ch].height != h)
      throw std::invalid_argument(std::string(what) + " must be " + std::to_string(w) + "x" +
                                  std::to_string(h));
}

}  // namespace

struct GlDepthOfField::State {
  postfx::PassTables tables;
  glpath::Program coc, downsample, blur_x, blur_y, composite;
  glpath::Buffer table0, table1;  // the method's SSBOs (bindings 0 and 1)
  glpath::PassTimers timers{kPassCount};
  int width = 0, height = 0, half_w = 0, half_h = 0;
  glpath::Texture color, depth, coc_full, half, tmp, circ_x, blurred, out;
  std::vector<float> staging;
};

GlDepthOfField::GlDepthOfField(const postfx::DofSettings& settings) : settings_(settings) {
  if (std::string err = postfx::validate(settings); !err.empty()) throw std::invalid_argument(err);
  state_ = std::make_unique<State>();
  State& s = *state_;
  s.tables = postfx::make_pass_tables(settings);
  s.coc = glpath::compute_program("coc.comp", kPostfxGlsl_coc_comp);
  s.downsample = glpath::compute_program("downsample.comp", kPostfxGlsl_downsample_comp);
  s.composite = glpath::compute_program("composite.comp", kPostfxGlsl_composite_comp);
  const postfx::PassTables& t = s.tables;
  switch (settings.method) {
    case postfx::Method::Poisson: {
      s.blur_x = glpath::compute_program("poisson.comp", kPostfxGlsl_poisson_comp);
      std::vector<glm::vec4> points;
      for (std::size_t i = 0; i < t.poisson_x.size(); ++i)
        points.emplace_back(t.poisson_x[i], t.poisson_y[i], t.poisson_length[i], 0.0f);
      s.table0 = glpath::buffer(points);
      set_uniform(s.blur_x.get(), "u_poissonCount", static_cast<int>(points.size()));
      set_uniform(s.blur_x.get(), "u_poissonDepthAware", settings.poisson_depth_aware ? 1 : 0);
      break;
    }
    case postfx::Method::Gaussian: {
      s.blur_x = glpath::compute_program("gaussian.comp", kPostfxGlsl_gaussian_comp);
      std::vector<glm::vec2> taps;
      for (std::size_t i = 0; i < t.gauss_offsets.size(); ++i)
        taps.emplace_back(t.gauss_offsets[i], t.gauss_weights[i]);
      s.table0 = glpath::buffer(taps);
      set_uniform(s.blur_x.get(), "u_gaussTaps", static_cast<int>(taps.size()));
      break;
    }
    case postfx::Method::Circular: {
      s.blur_x = glpath::compute_program("circular_x.comp", kPostfxGlsl_circular_x_comp);
      s.blur_y = glpath::compute_program("circular_y.comp", kPostfxGlsl_circular_y_comp);
      const int taps = static_cast<int>(t.circ_offsets.size());
      std::vector<glm::vec4> weights;
      for (int c = 0; c < t.circ_components; ++c)
        for (int i = 0; i < taps; ++i)
          weights.emplace_back(t.circ_x_re[c][i], t.circ_x_im[c][i], t.circ_y_re[c][i],
                               t.circ_y_im[c][i]);
      s.table0 = glpath::buffer(t.circ_offsets);
      s.table1 = glpath::buffer(weights);
      for (GLuint p : {s.blur_x.get(), s.blur_y.get()}) {
        set_uniform(p, "u_circComponents", t.circ_components);
        set_uniform(p, "u_circTaps", taps);
      }
      break;
    }
  }
  set_coc(settings.coc);
  glpath::check_errors("building the post-FX programs");
}

GlDepthOfField::~GlDepthOfField() = default;

void GlDepthOfField::set_coc(const postfx::CocSettings& coc) {
  postfx::DofSettings next = settings_;
  next.coc = coc;
  if (std::string err = postfx::validate(next); !err.empty()) throw std::invalid_argument(err);
  settings_.coc = coc;
  // The scale depends on the width; the rest is set here and the scale in upload().
  const GLuint p = state_->coc.get();
  set_uniform(p, "u_cocModel", coc.model == postfx::CocModelKind::ThinLens ? 0 : 1);
  set_uniform(p, "u_focusM", coc.lens.focus_m);
  set_uniform(p, "u_focalRangeM", coc.focal_range_m);
  set_uniform(p, "u_maxCocPx", coc.max_coc_px);
  if (state_->width > 0)
    set_uniform(p, "u_scalePx", postfx::make_coc_params(coc, state_->width).scale_px);
}

void GlDepthOfField::upload(const postfx::ConstRgbView& color, postfx::ConstImageView depth) {
  State& s = *state_;
  const int w = color.width(), h = color.height();
  if (w <= 0 || h <= 0) throw std::invalid_argument("image size must be positive");
  for (int ch = 0; ch < 3; ++ch)
    if (color.c[ch].width != w || color.c[ch].height != h)
      throw std::invalid_argument("colour planes must all be the same size");
  if (depth.width != w || depth.height != h)
    throw std::invalid_argument("depth must be the size of the colour image");
  if (w != s.width || h != s.height) {
    s.width = w;
    s.height = h;
    s.half_w = (w + 1) / 2;
    s.half_h = (h + 1) / 2;
    s.color = glpath::texture_2d(GL_RGBA32F, w, h);
    s.depth = glpath::texture_2d(GL_R32F, w, h);
    s.coc_full = glpath::texture_2d(GL_R32F, w, h);
    s.out = glpath::texture_2d(GL_RGBA32F, w, h);
    s.half = glpath::texture_2d(GL_RGBA32F, s.half_w, s.half_h);
    s.blurred = glpath::texture_2d(GL_RGBA32F, s.half_w, s.half_h);
    s.tmp = settings_.method == postfx::Method::Gaussian
                ? glpath::texture_2d(GL_RGBA32F, s.half_w, s.half_h)
                : glpath::Texture();
    s.circ_x =
        settings_.method == postfx::Method::Circular
            ? glpath::texture_2d_array(GL_RGBA32F, s.half_w, s.half_h, 2 * s.tables.circ_components)
            : glpath::Texture();
    set_uniform(s.coc.get(), "u_scalePx", postfx::make_coc_params(settings_.coc, w).scale_px);
  }
  s.staging.resize(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    float* dst = s.staging.data() + static_cast<std::size_t>(y) * w * 4;
    const float *r = color.c[0].row(y), *g = color.c[1].row(y), *b = color.c[2].row(y);
    for (int x = 0; x < w; ++x) {
      dst[4 * x] = r[x];
      dst[4 * x + 1] = g[x];
      dst[4 * x + 2] = b[x];
      dst[4 * x + 3] = 1.0f;
    }
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTextureSubImage2D(s.color.get(), 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, s.staging.data());
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(depth.stride));
  glTextureSubImage2D(s.depth.get(), 0, 0, 0, w, h, GL_RED, GL_FLOAT, depth.data);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glpath::check_errors("uploading the frame");
}

void GlDepthOfField::run_passes(postfx::PassTimes* gpu_times) {
  State& s = *state_;
  if (s.width == 0) throw std::logic_error("GlDepthOfField::run_passes before upload");

  s.timers.begin(kCoc);
  glUseProgram(s.coc.get());
  glBindTextureUnit(0, s.depth.get());
  bind_output(s.coc_full.get(), GL_R32F);
  dispatch(s.width, s.height);
  s.timers.end();

  s.timers.begin(kDownsample);
  glUseProgram(s.downsample.get());
  glBindTextureUnit(0, s.color.get());
  glBindTextureUnit(1, s.coc_full.get());
  bind_output(s.half.get(), GL_RGBA32F);
  dispatch(s.half_w, s.half_h);
  s.timers.end();

  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, s.table0.get());
  if (s.table1.get()) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, s.table1.get());
  switch (settings_.method) {
    case postfx::Method::Poisson:
      s.timers.begin(kBlurX);
      glUseProgram(s.blur_x.get());
      glBindTextureUnit(0, s.half.get());
      bind_output(s.blurred.get(), GL_RGBA32F);
      dispatch(s.half_w, s.half_h);
      s.timers.end();
      break;
    case postfx::Method::Gaussian:
      glUseProgram(s.blur_x.get());
      glBindTextureUnit(1, s.half.get());
      s.timers.begin(kBlurX);
      set_uniform(s.blur_x.get(), "u_alongX", 1);
      glBindTextureUnit(0, s.half.get());
      bind_output(s.tmp.get(), GL_RGBA32F);
      dispatch(s.half_w, s.half_h);
      s.timers.end();
      s.timers.begin(kBlurY);
      set_uniform(s.blur_x.get(), "u_alongX", 0);
      glBindTextureUnit(0, s.tmp.get());
      bind_output(s.blurred.get(), GL_RGBA32F);
      dispatch(s.half_w, s.half_h);
      s.timers.end();
      break;
    case postfx::Method::Circular:
      s.timers.begin(kBlurX);
      glUseProgram(s.blur_x.get());
      glBindTextureUnit(0, s.half.get());
      bind_output(s.circ_x.get(), GL_RGBA32F, true);
      dispatch(s.half_w, s.half_h);
      s.timers.end();
      s.timers.begin(kBlurY);
      glUseProgram(s.blur_y.get());
      glBindTextureUnit(0, s.circ_x.get());
      glBindTextureUnit(1, s.half.get());
      bind_output(s.blurred.get(), GL_RGBA32F);
      dispatch(s.half_w, s.half_h);
      s.timers.end();
      break;
  }

  s.timers.begin(kComposite);
  glUseProgram(s.composite.get());
  glBindTextureUnit(0, s.color.get());
  glBindTextureUnit(1, s.coc_full.get());
  glBindTextureUnit(2, s.blurred.get());
  bind_output(s.out.get(), GL_RGBA32F);
  dispatch(s.width, s.height);
  s.timers.end();
  glpath::check_errors("running the post-FX passes");

  const std::vector<double> ms = s.timers.results_ms();  // waits for the GPU
  if (gpu_times) *gpu_times = {ms[kCoc], ms[kDownsample], ms[kBlurX], ms[kBlurY], ms[kComposite]};
}

void GlDepthOfField::download(const postfx::RgbView& out) {
  State& s = *state_;
  check_size(out, s.width, s.height, "the output");
  read_rgba(s.out.get(), s.width, s.height, s.staging, &out, nullptr);
}

void GlDepthOfField::apply(const postfx::ConstRgbView& color, postfx::ConstImageView depth,
                           const postfx::RgbView& out, postfx::PassTimes* gpu_times) {
  check_size(out, color.width(), color.height(), "the output");
  upload(color, depth);
  run_passes(gpu_times);
  download(out);
}

void GlDepthOfField::read_coc(const postfx::ImageView& out) {
  State& s = *state_;
  if (out.width != s.width || out.height != s.height)
    throw std::invalid_argument("read_coc: the plane must be the frame's size");
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(out.stride));
  glGetTextureImage(s.coc_full.get(), 0, GL_RED, GL_FLOAT,
                    static_cast<GLsizei>(out.stride * out.height * sizeof(float)), out.data);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glpath::check_errors("reading the CoC back");
}

void GlDepthOfField::read_half(const postfx::RgbView& color, const postfx::ImageView& coc) {
  State& s = *state_;
  check_size(color, s.half_w, s.half_h, "read_half's colour");
  if (coc.width != s.half_w || coc.height != s.half_h)
    throw std::invalid_argument("read_half: the CoC plane must be quarter-res");
  read_rgba(s.half.get(), s.half_w, s.half_h, s.staging, &color, &coc);
}

void GlDepthOfField::read_blurred(const postfx::RgbView& out) {
  State& s = *state_;
  check_size(out, s.half_w, s.half_h, "read_blurred's output");
  read_rgba(s.blurred.get(), s.half_w, s.half_h, s.staging, &out, nullptr);
}

}  // namespace postfx_gl
