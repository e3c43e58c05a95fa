#include "gl_stage.h"

#include <chrono>

#include "engine_gl/renderer_gl.h"
#include "glpath/context.h"
#include "postfx_gl/dof_gl.h"

namespace gamewin {
namespace {

class GlPostFx : public game::PostFxStage {
 public:
  explicit GlPostFx(const engine::Scene& scene) : renderer_(scene) {}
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
  void configure(const game::DofChoice& choice, const postfx::CocSettings& coc) override {
    if (!dof_ || !(choice == choice_)) {
      dof_ = std::make_unique<postfx_gl::GlDepthOfField>(game::dof_settings(choice, coc));
      choice_ = choice;
    } else {
      dof_->set_coc(coc);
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
