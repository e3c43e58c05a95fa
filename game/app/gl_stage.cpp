#include "gl_stage.h"

#include <algorithm>
#include <chrono>

#include "engine_gl/renderer_gl.h"
#include "glpath/context.h"
#include "glpath/gl.h"
#include "postfx_gl/dof_gl.h"

namespace gamewin {
namespace {

// The iron sights' layer (game/include/game/sights.h) into the renderer's textures, as
// game::composite_sights does on the CPU: its premultiplied colour over the colour, and its
// depth, where it has one, into the depth (and the colour's alpha, where the renderer keeps
// a copy of the depth).
constexpr const char* kSightsComp = R"(#version 450
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0, rgba32f) uniform image2D u_color;
layout(binding = 1, r32f) uniform image2D u_depth;
layout(binding = 2, rgba32f) uniform readonly image2D u_layer;
layout(binding = 3, r32f) uniform readonly image2D u_layer_depth;
uniform int u_x0, u_y0, u_width, u_height;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= u_width || p.y >= u_height) return;
  vec4 s = imageLoad(u_layer, p);
  if (s.a <= 0.0) return;
  ivec2 q = p + ivec2(u_x0, u_y0);
  vec4 c = imageLoad(u_color, q);
  c.rgb = s.rgb + (1.0 - s.a) * c.rgb;
  float d = imageLoad(u_layer_depth, p).r;
  if (!isinf(d)) {
    imageStore(u_depth, q, vec4(d));
    c.a = d;
  }
  imageStore(u_color, q, c);
}
)";

class GlPostFx : public game::PostFxStage {
 public:
  explicit GlPostFx(const engine::Scene& scene)
      : renderer_(scene), sights_(glpath::compute_program("sights.comp", kSightsComp)) {}
  game::FramePathKind kind() const override { return game::FramePathKind::Gl; }
  // The frame stays on the GPU for the depth of field; only the depth comes back (the
  // crosshair probe reads it), and the colour when the sharp view shows it.
  bool render(const engine::Camera& camera, const engine::RenderSettings& settings,
              engine::Frame& frame, game::FrameTimes& times, bool need_color) override {
    engine_gl::GlRenderTimes gpu;
    renderer_.render_to_textures(camera, settings, &gpu);
    if (need_color)
      renderer_.read_frame(frame);
    else
      renderer_.read_depth(frame);
    width_ = settings.width;
    height_ = settings.height;
    times.setup_ms = 0;  // no CPU set-up: the meshes stay on the GPU
    times.raster_ms = gpu.gbuffer_ms;
    times.light_ms = gpu.light_ms;
    return true;
  }
  void add_sights(const game::SightsLayer& layer, const engine::Frame&) override {
    if (layer.empty()) return;
    if (layer.width > layer_w_ || layer.height > layer_h_) {
      layer_w_ = std::max(layer.width, layer_w_);
      layer_h_ = std::max(layer.height, layer_h_);
      layer_color_ = glpath::texture_2d(GL_RGBA32F, layer_w_, layer_h_);
      layer_depth_ = glpath::texture_2d(GL_R32F, layer_w_, layer_h_);
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(layer_color_.get(), 0, 0, 0, layer.width, layer.height, GL_RGBA, GL_FLOAT,
                        layer.rgba.data());
    glTextureSubImage2D(layer_depth_.get(), 0, 0, 0, layer.width, layer.height, GL_RED, GL_FLOAT,
                        layer.depth.data());
    const GLuint program = sights_.get();
    glUseProgram(program);
    glBindImageTexture(0, renderer_.color_texture(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
    glBindImageTexture(1, renderer_.depth_texture(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32F);
    glBindImageTexture(2, layer_color_.get(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA32F);
    glBindImageTexture(3, layer_depth_.get(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32F);
    glpath::set_uniform(program, "u_x0", layer.x0);
    glpath::set_uniform(program, "u_y0", layer.y0);
    glpath::set_uniform(program, "u_width", layer.width);
    glpath::set_uniform(program, "u_height", layer.height);
    glDispatchCompute(static_cast<GLuint>((layer.width + 7) / 8),
                      static_cast<GLuint>((layer.height + 7) / 8), 1);
    // The depth of field reads both textures next, as images and through samplers.
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    glpath::check_errors("drawing the iron sights");
  }
  void configure(const game::DofChoice& choice, const postfx::CocSettings& coc) override {
    if (!dof_ || !(choice == choice_)) {
      dof_ = std::make_unique<postfx_gl::GlDepthOfField>(game::dof_settings(choice, coc));
      choice_ = choice;
    } else {
      dof_->set_coc(game::dof_settings(choice, coc).coc);
    }
  }
  void apply(const postfx::ConstRgbView&, postfx::ConstImageView, const postfx::RgbView& out,
             postfx::PassTimes* times) override {
    dof_->use_textures(renderer_.color_texture(), renderer_.depth_texture(), width_, height_);
    dof_->run_passes(times);
    dof_->download(out);
  }
  void read_coc(const postfx::ImageView& out) override { dof_->read_coc(out); }
  std::size_t working_bytes() const override { return 0; }  // GPU memory: not reported

 private:
  engine_gl::GlRenderer renderer_;
  glpath::Program sights_;
  glpath::Texture layer_color_, layer_depth_;  // the sights' layer, grown as needed
  int layer_w_ = 0, layer_h_ = 0;
  std::unique_ptr<postfx_gl::GlDepthOfField> dof_;
  game::DofChoice choice_;
  int width_ = 0, height_ = 0;  // of the frame render() drew
};

}  // namespace

std::unique_ptr<game::PostFxStage> make_gl_stage(const engine::Scene& scene, std::string& why) {
  try {
    glpath::require_gl45();
    auto stage = std::make_unique<GlPostFx>(scene);
    // Build the default chain now, so a shader that does not compile says so at start-up.
    stage->configure(game::DofChoice{}, postfx::CocSettings{});
    return stage;
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

std::shared_ptr<void> make_headless_gl_context(std::string& why) {
  try {
    return std::shared_ptr<glpath::Context>(glpath::Context::headless());
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

}  // namespace gamewin
