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
  bool render(const engine::Camera& camera, const engine::RenderSettings& settings,
              engine::Frame& frame, game::FrameTimes& times) override {
    engine_gl::GlRenderTimes gpu;
    renderer_.render(camera, settings, frame, &gpu);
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
  void apply(const postfx::ConstRgbView& color, postfx::ConstImageView depth,
             const postfx::RgbView& out, postfx::PassTimes* times) override {
    dof_->apply(color, depth, out, times);
  }
  void read_coc(const postfx::ImageView& out) override { dof_->read_coc(out); }
  std::size_t working_bytes() const override { return 0; }  // GPU memory: not reported

 private:
  engine_gl::GlRenderer renderer_;
  std::unique_ptr<postfx_gl::GlDepthOfField> dof_;
  game::DofChoice choice_;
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
