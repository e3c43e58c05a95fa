// The layered method's GL passes: its own downsample, the tiles and their dilation, the
// two-layer gather and the composite, each layered_<pass>.comp; the ring points as an SSBO.
#include <glm/vec2.hpp>

#include "gl_method.h"
#include "layered_composite.comp.h"
#include "layered_dilate.comp.h"
#include "layered_downsample.comp.h"
#include "layered_gather.comp.h"
#include "layered_highlights.comp.h"
#include "layered_splat.comp.h"
#include "layered_tiles.comp.h"
#include "methods/layered/layered.h"

namespace postfx_gl {
namespace {

class LayeredGl final : public GlMethodChain {
 public:
  explicit LayeredGl(const postfx::MethodParams& params)
      : downsample_(glpath::compute_program("layered_downsample.comp",
                                            kPostfxGlsl_layered_downsample_comp)),
        tiles_(glpath::compute_program("layered_tiles.comp", kPostfxGlsl_layered_tiles_comp)),
        dilate_(glpath::compute_program("layered_dilate.comp", kPostfxGlsl_layered_dilate_comp)),
        gather_(glpath::compute_program("layered_gather.comp", kPostfxGlsl_layered_gather_comp)),
        highlights_(glpath::compute_program("layered_highlights.comp",
                                            kPostfxGlsl_layered_highlights_comp)),
        splat_(glpath::compute_program("layered_splat.comp", kPostfxGlsl_layered_splat_comp)),
        composite_(
            glpath::compute_program("layered_composite.comp", kPostfxGlsl_layered_composite_comp)) {
    const postfx::LayeredTables t = postfx::make_layered_tables(params);
    std::vector<glm::vec2> points;
    for (std::size_t i = 0; i < t.ring_x.size(); ++i) points.emplace_back(t.ring_x[i], t.ring_y[i]);
    rings_ = glpath::buffer(points);
    glpath::set_uniform(gather_.get(), "u_rings", t.rings);
    glpath::set_uniform(gather_.get(), "u_ringCount", static_cast<int>(points.size()));
    glpath::set_uniform(gather_.get(), "u_lensInversion", t.lens_inversion);
    glpath::set_uniform(highlights_.get(), "u_lensInversion", t.lens_inversion);
    glpath::set_uniform(splat_.get(), "u_lensInversion", t.lens_inversion);
    for (GLuint program : {gather_.get(), highlights_.get(), splat_.get()})
      glpath::set_uniform(program, "u_catEye", t.cat_eye);
    passes_ = {
        {"downsample",
         [this](const GlHalfRes& h) {
           glUseProgram(downsample_.get());
           glBindTextureUnit(0, h.color);
           glBindTextureUnit(1, h.coc);
           bind_output(h.half, GL_RGBA32F);
           glBindImageTexture(1, share_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
           dispatch(h.width, h.height);
         }},
        {"highlights",
         [this](const GlHalfRes& h) {
           glUseProgram(highlights_.get());
           glBindBufferBase(GL_UNIFORM_BUFFER, 0, h.coc_params);
           glBindTextureUnit(0, h.half);
           glBindTextureUnit(1, h.color);
           bind_output(excess_.get(), GL_RGBA32F);
           glBindImageTexture(1, offset_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RG32F);
           dispatch(h.width, h.height);
         }},
        {"tiles",
         [this](const GlHalfRes& h) {
           glUseProgram(tiles_.get());
           glBindTextureUnit(0, h.coc);
           bind_output(tiles_tex_.get(), GL_RG32F);
           dispatch(tile_w_, tile_h_);
         }},
        {"dilate",
         [this](const GlHalfRes& h) {
           glUseProgram(dilate_.get());
           glpath::set_uniform(dilate_.get(), "u_tileRadius",
                               postfx::layered_tile_radius(h.max_coc_px));
           glBindTextureUnit(0, tiles_tex_.get());
           bind_output(reach_.get(), GL_R32F);
           dispatch(tile_w_, tile_h_);
         }},
        // The CPU's lists: here the gather subtracts the excess image and the splat scans it.
        {"bin", [](const GlHalfRes&) {}},
        {"gather",
         [this](const GlHalfRes& h) {
           glUseProgram(gather_.get());
           glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, rings_.get());
           glBindBufferBase(GL_UNIFORM_BUFFER, 0, h.coc_params);
           glBindTextureUnit(0, h.half);
           glBindTextureUnit(1, share_.get());
           glBindTextureUnit(2, reach_.get());
           glBindTextureUnit(3, excess_.get());
           bind_output(near_.get(), GL_RGBA32F);
           glBindImageTexture(1, h.blurred, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
           glBindImageTexture(2, near_coc_.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
           dispatch(h.width, h.height);
         }},
        {"splat",
         [this](const GlHalfRes& h) {
           glUseProgram(splat_.get());
           glBindBufferBase(GL_UNIFORM_BUFFER, 0, h.coc_params);
           glBindTextureUnit(0, h.half);
           glBindTextureUnit(1, share_.get());
           glBindTextureUnit(2, reach_.get());
           glBindTextureUnit(3, excess_.get());
           glBindTextureUnit(4, near_coc_.get());
           glBindTextureUnit(5, offset_.get());
           glBindImageTexture(0, near_.get(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
           glBindImageTexture(1, h.blurred, 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
           dispatch(h.width, h.height);
         }},
        {"composite",
         [this](const GlHalfRes& h) {
           glUseProgram(composite_.get());
           glBindTextureUnit(0, h.color);
           glBindTextureUnit(1, h.coc);
           glBindTextureUnit(2, reach_.get());
           glBindTextureUnit(3, near_.get());
           glBindTextureUnit(4, h.blurred);
           glBindTextureUnit(5, h.half);
           bind_output(h.out, GL_RGBA32F);
           dispatch(h.full_width, h.full_height);
         }},
    };
  }
  void resize(int w, int h) override {
    share_ = glpath::texture_2d(GL_R32F, w, h);
    excess_ = glpath::texture_2d(GL_RGBA32F, w, h);
    offset_ = glpath::texture_2d(GL_RG32F, w, h);
    near_ = glpath::texture_2d(GL_RGBA32F, w, h);
    near_coc_ = glpath::texture_2d(GL_R32F, w, h);
    tile_w_ = (w + postfx::kLayeredTileHalf - 1) / postfx::kLayeredTileHalf;
    tile_h_ = (h + postfx::kLayeredTileHalf - 1) / postfx::kLayeredTileHalf;
    tiles_tex_ = glpath::texture_2d(GL_RG32F, tile_w_, tile_h_);
    reach_ = glpath::texture_2d(GL_R32F, tile_w_, tile_h_);
  }
  const std::vector<GlPass>& passes() const override { return passes_; }

 private:
  glpath::Program downsample_, tiles_, dilate_, gather_, highlights_, splat_, composite_;
  glpath::Buffer rings_;
  glpath::Texture share_, excess_, offset_, near_, near_coc_, tiles_tex_, reach_;
  int tile_w_ = 0, tile_h_ = 0;
  std::vector<GlPass> passes_;
};

}  // namespace

const GlMethodModule& layered_gl_module() {
  static const GlMethodModule m{
      "layered",
      [](const postfx::MethodParams& p) -> std::unique_ptr<GlMethodChain> {
        return std::make_unique<LayeredGl>(p);
      },
      true, true};
  return m;
}

}  // namespace postfx_gl
