// The circular kernel's GL pass: circular_x.comp into a layered texture (real and imaginary
// per component), then circular_y.comp; offsets and weights as SSBOs.
#include <glm/vec4.hpp>

#include "circular_x.comp.h"
#include "circular_y.comp.h"
#include "gl_method.h"
#include "methods/circular/circular.h"

namespace postfx_gl {
namespace {

class CircularGl final : public GlMethodChain {
 public:
  explicit CircularGl(const postfx::MethodParams& params)
      : x_(glpath::compute_program("circular_x.comp", kPostfxGlsl_circular_x_comp)),
        y_(glpath::compute_program("circular_y.comp", kPostfxGlsl_circular_y_comp)) {
    const postfx::CircularTables t = postfx::make_circular_tables(params);
    components_ = t.components;
    const int taps = static_cast<int>(t.offsets.size());
    std::vector<glm::vec4> weights;
    for (int c = 0; c < t.components; ++c)
      for (int i = 0; i < taps; ++i)
        weights.emplace_back(t.x_re[c][i], t.x_im[c][i], t.y_re[c][i], t.y_im[c][i]);
    offsets_ = glpath::buffer(t.offsets);
    weights_ = glpath::buffer(weights);
    for (GLuint p : {x_.get(), y_.get()}) {
      glpath::set_uniform(p, "u_circComponents", t.components);
      glpath::set_uniform(p, "u_circTaps", taps);
    }
    auto bind_tables = [this] {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, offsets_.get());
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, weights_.get());
    };
    // One pass, as on the CPU (which runs the two halves in rolling bands of rows).
    passes_ = {{"blur", [this, bind_tables](const GlHalfRes& h) {
                  glUseProgram(x_.get());
                  bind_tables();
                  glBindTextureUnit(0, h.half);
                  bind_output(circ_x_.get(), GL_RGBA32F, true);
                  dispatch(h.width, h.height);
                  glUseProgram(y_.get());
                  bind_tables();
                  glBindTextureUnit(0, circ_x_.get());
                  glBindTextureUnit(1, h.half);
                  bind_output(h.blurred, GL_RGBA32F);
                  dispatch(h.width, h.height);
                }}};
  }
  void resize(int w, int h) override {
    circ_x_ = glpath::texture_2d_array(GL_RGBA32F, w, h, 2 * components_);
  }
  const std::vector<GlPass>& passes() const override { return passes_; }

 private:
  glpath::Program x_, y_;
  glpath::Buffer offsets_, weights_;
  int components_ = 0;
  glpath::Texture circ_x_;  // (re, im) x component layers, rgb each
  std::vector<GlPass> passes_;
};

}  // namespace

const GlMethodModule& circular_gl_module() {
  static const GlMethodModule m{
      "circular", [](const postfx::MethodParams& p) -> std::unique_ptr<GlMethodChain> {
        return std::make_unique<CircularGl>(p);
      }};
  return m;
}

}  // namespace postfx_gl
