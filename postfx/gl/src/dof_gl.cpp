#include "postfx_gl/dof_gl.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "coc.comp.h"
#include "composite.comp.h"
#include "downsample.comp.h"
#include "gl_method.h"
#include "glpath/context.h"
#include "glpath/gl.h"
#include "passes.h"

namespace postfx_gl {

namespace {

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
  glpath::Program coc, downsample, composite;
  std::unique_ptr<GlMethodChain> method;
  bool downsamples = false, composites = false;
  std::vector<std::string> pass_names;
  std::unique_ptr<glpath::PassTimers> timers;
  glpath::Buffer coc_params;  // the std140 block of coc.comp (shaders/coc_params.glsl)
  int width = 0, height = 0, half_w = 0, half_h = 0;
  glpath::Texture color, depth, coc_full, half, blurred, out;
  GLuint in_color = 0, in_depth = 0;  // what the passes read: ours (upload) or the caller's
  std::vector<float> staging;
};

GlDepthOfField::GlDepthOfField(const postfx::DofSettings& settings) : settings_(settings) {
  if (std::string err = postfx::validate(settings); !err.empty()) throw std::invalid_argument(err);
  state_ = std::make_unique<State>();
  State& s = *state_;
  s.coc = glpath::compute_program("coc.comp", kPostfxGlsl_coc_comp);
  s.downsample = glpath::compute_program("downsample.comp", kPostfxGlsl_downsample_comp);
  s.composite = glpath::compute_program("composite.comp", kPostfxGlsl_composite_comp);
  const GlMethodModule& module = gl_method_module(settings.method);
  s.method = module.make(settings.params);
  s.downsamples = module.downsamples;
  s.composites = module.composites;
  s.pass_names = {"coc"};
  if (!s.downsamples) s.pass_names.push_back("downsample");
  for (const GlPass& p : s.method->passes()) s.pass_names.push_back(p.name);
  if (!s.composites) s.pass_names.push_back("composite");
  s.timers = std::make_unique<glpath::PassTimers>(static_cast<int>(s.pass_names.size()));
  s.coc_params = glpath::dynamic_buffer(sizeof(postfx::CocParams));
  set_coc(settings.coc);
  glpath::check_errors("building the post-FX programs");
}

GlDepthOfField::~GlDepthOfField() = default;

const std::vector<std::string>& GlDepthOfField::pass_names() const {
  return state_->pass_names;
}

void GlDepthOfField::set_coc(const postfx::CocSettings& coc) {
  postfx::DofSettings next = settings_;
  next.coc = coc;
  if (std::string err = postfx::validate(next); !err.empty()) throw std::invalid_argument(err);
  settings_.coc = coc;
  upload_coc_params();
}

// The scale depends on the width, so the block is written again when the size changes.
void GlDepthOfField::upload_coc_params() {
  State& s = *state_;
  const postfx::CocParams p = postfx::make_coc_params(settings_.coc, std::max(s.width, 1));
  glNamedBufferSubData(s.coc_params.get(), 0, sizeof p, &p);
}

void GlDepthOfField::resize(int w, int h) {
  State& s = *state_;
  if (w <= 0 || h <= 0) throw std::invalid_argument("image size must be positive");
  if (w == s.width && h == s.height) return;
  s.width = w;
  s.height = h;
  s.half_w = (w + 1) / 2;
  s.half_h = (h + 1) / 2;
  s.color = glpath::Texture();  // made by upload() when used
  s.depth = glpath::Texture();
  s.coc_full = glpath::texture_2d(GL_R32F, w, h);
  s.out = glpath::texture_2d(GL_RGBA32F, w, h);
  s.half = glpath::texture_2d(GL_RGBA32F, s.half_w, s.half_h);
  s.blurred = glpath::texture_2d(GL_RGBA32F, s.half_w, s.half_h);
  s.method->resize(s.half_w, s.half_h);
  upload_coc_params();
}

void GlDepthOfField::use_textures(unsigned color_texture, unsigned depth_texture, int width,
                                  int height) {
  resize(width, height);
  state_->in_color = color_texture;
  state_->in_depth = depth_texture;
}

void GlDepthOfField::upload(const postfx::ConstRgbView& color, postfx::ConstImageView depth) {
  State& s = *state_;
  const int w = color.width(), h = color.height();
  for (int ch = 0; ch < 3; ++ch)
    if (color.c[ch].width != w || color.c[ch].height != h)
      throw std::invalid_argument("colour planes must all be the same size");
  if (depth.width != w || depth.height != h)
    throw std::invalid_argument("depth must be the size of the colour image");
  resize(w, h);
  if (!s.color.get()) {
    s.color = glpath::texture_2d(GL_RGBA32F, w, h);
    s.depth = glpath::texture_2d(GL_R32F, w, h);
  }
  s.in_color = s.color.get();
  s.in_depth = s.depth.get();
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
  if (s.in_color == 0) throw std::logic_error("GlDepthOfField::run_passes before its input");
  int pass = 0;

  s.timers->begin(pass++);
  glUseProgram(s.coc.get());
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, s.coc_params.get());
  glBindTextureUnit(0, s.in_depth);
  bind_output(s.coc_full.get(), GL_R32F);
  dispatch(s.width, s.height);
  s.timers->end();

  if (!s.downsamples) {
    s.timers->begin(pass++);
    glUseProgram(s.downsample.get());
    glBindTextureUnit(0, s.in_color);
    glBindTextureUnit(1, s.coc_full.get());
    bind_output(s.half.get(), GL_RGBA32F);
    dispatch(s.half_w, s.half_h);
    s.timers->end();
  }

  const GlHalfRes half{s.half.get(), s.blurred.get(),          s.half_w,          s.half_h,
                       s.in_color,   s.coc_full.get(),         s.out.get(),       s.width,
                       s.height,     settings_.coc.max_coc_px, s.coc_params.get()};
  for (const GlPass& p : s.method->passes()) {
    s.timers->begin(pass++);
    p.run(half);
    s.timers->end();
  }

  if (!s.composites) {
    s.timers->begin(pass++);
    glUseProgram(s.composite.get());
    glBindTextureUnit(0, s.in_color);
    glBindTextureUnit(1, s.coc_full.get());
    glBindTextureUnit(2, s.blurred.get());
    bind_output(s.out.get(), GL_RGBA32F);
    dispatch(s.width, s.height);
    s.timers->end();
  }
  glpath::check_errors("running the post-FX passes");

  const std::vector<double> ms = s.timers->results_ms();  // waits for the GPU
  if (gpu_times) {
    gpu_times->passes.clear();
    for (std::size_t i = 0; i < s.pass_names.size(); ++i)
      gpu_times->passes.push_back({s.pass_names[i], ms[i]});
  }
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
