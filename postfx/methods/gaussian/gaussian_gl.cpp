// The Gaussian's GL pass: gaussian.comp along x into a temporary, then along y.
#include <glm/vec2.hpp>

#include "gaussian.comp.h"
#include "gl_method.h"
#include "methods/gaussian/gaussian.h"

namespace postfx_gl {
namespace {

class GaussianGl final : public GlMethodChain {
 public:
  explicit GaussianGl(const postfx::MethodParams& params)
      : program_(glpath::compute_program("gaussian.comp", kPostfxGlsl_gaussian_comp)) {
    const postfx::GaussianTables t = postfx::make_gaussian_tables(params);
    std::vector<glm::vec2> taps;
    for (std::size_t i = 0; i < t.offsets.size(); ++i)
      taps.emplace_back(t.offsets[i], t.weights[i]);
    taps_ = glpath::buffer(taps);
    glpath::set_uniform(program_.get(), "u_gaussTaps", static_cast<int>(taps.size()));
    auto pass = [this](bool along_x) {
      return [this, along_x](const GlHalfRes& h) {
        glUseProgram(program_.get());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, taps_.get());
        glBindTextureUnit(1, h.half);  // the CoC
        glpath::set_uniform(program_.get(), "u_alongX", along_x ? 1 : 0);
        glBindTextureUnit(0, along_x ? h.half : tmp_.get());
        bind_output(along_x ? tmp_.get() : h.blurred, GL_RGBA32F);
        dispatch(h.width, h.height);
      };
    };
    // One pass, as on the CPU (which runs the two halves in rolling bands of rows).
    passes_ = {{"blur", [x = pass(true), y = pass(false)](const GlHalfRes& h) {
                  x(h);
                  y(h);
                }}};
  }
  void resize(int w, int h) override { tmp_ = glpath::texture_2d(GL_RGBA32F, w, h); }
  const std::vector<GlPass>& passes() const override { return passes_; }

 private:
  glpath::Program program_;
  glpath::Buffer taps_;
  glpath::Texture tmp_;  // the x pass's output
  std::vector<GlPass> passes_;
};

}  // namespace

const GlMethodModule& gaussian_gl_module() {
  static const GlMethodModule m{
      "gaussian", [](const postfx::MethodParams& p) -> std::unique_ptr<GlMethodChain> {
        return std::make_unique<GaussianGl>(p);
      }};
  return m;
}

}  // namespace postfx_gl
