// Poisson's GL pass: poisson.comp over the quarter-res frame, the disc's points as an SSBO.
#include <glm/vec4.hpp>

#include "gl_method.h"
#include "methods/poisson/poisson.h"
#include "poisson.comp.h"

namespace postfx_gl {
namespace {

class PoissonGl final : public GlMethodChain {
 public:
  explicit PoissonGl(const postfx::MethodParams& params)
      : program_(glpath::compute_program("poisson.comp", kPostfxGlsl_poisson_comp)) {
    const postfx::PoissonTables t = postfx::make_poisson_tables(params);
    std::vector<glm::vec4> points;
    for (std::size_t i = 0; i < t.x.size(); ++i)
      points.emplace_back(t.x[i], t.y[i], t.length[i], 0.0f);
    points_ = glpath::buffer(points);
    glpath::set_uniform(program_.get(), "u_poissonCount", static_cast<int>(points.size()));
    glpath::set_uniform(program_.get(), "u_poissonDepthAware", t.depth_aware ? 1 : 0);
    passes_ = {{"gather", [this](const GlHalfRes& h) {
                  glUseProgram(program_.get());
                  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, points_.get());
                  glBindTextureUnit(0, h.half);
                  bind_output(h.blurred, GL_RGBA32F);
                  dispatch(h.width, h.height);
                }}};
  }
  void resize(int, int) override {}
  const std::vector<GlPass>& passes() const override { return passes_; }

 private:
  glpath::Program program_;
  glpath::Buffer points_;
  std::vector<GlPass> passes_;
};

}  // namespace

const GlMethodModule& poisson_gl_module() {
  static const GlMethodModule m{
      "poisson", [](const postfx::MethodParams& p) -> std::unique_ptr<GlMethodChain> {
        return std::make_unique<PoissonGl>(p);
      }};
  return m;
}

}  // namespace postfx_gl
