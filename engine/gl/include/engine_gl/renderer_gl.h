// The GL path of the renderer: the scene drawn into a G-buffer by GL's rasteriser, then the
// light pass as a compute shader built from the same GLSL as the software renderer's light
// reference (engine/shaders/light_*.glsl). Same output as engine::Renderer: a Frame.
#pragma once

#include <memory>

#include "engine/renderer.h"
#include "engine/scene.h"

namespace engine_gl {

struct GlRenderTimes {
  double gbuffer_ms = 0;  // GPU time of the geometry + material pass
  double light_ms = 0;    // GPU time of the light pass
};

// Needs a current GL 4.5 core context (glpath::Context) for its whole life. The scene must
// outlive the renderer. Pinhole cameras only: lens_offset, focus_distance and jitter (the
// ground truth's) are refused.
class GlRenderer {
 public:
  // Uploads meshes and textures (mipmapped, sRGB-decoded by GL). Throws glpath::GlError.
  explicit GlRenderer(const engine::Scene& scene);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Renders and reads back; frame is resized to settings' size.
  void render(const engine::Camera& camera, const engine::RenderSettings& settings,
              engine::Frame& frame, GlRenderTimes* times = nullptr);

  // Renders into textures that stay on the GPU, for a GL pass to read directly (the GL depth
  // of field: no read-back and upload between them).
  void render_to_textures(const engine::Camera& camera, const engine::RenderSettings& settings,
                          GlRenderTimes* times = nullptr);
  // The last render's textures: linear HDR colour in rgb (RGBA32F), depth in metres (R32F,
  // +inf for sky). Owned by the renderer; valid until the next render of another size.
  unsigned color_texture() const;  // GL texture names (GLuint)
  unsigned depth_texture() const;
  // The last render read back, whole or only its depth plane (frame is resized to match).
  void read_frame(engine::Frame& frame);
  void read_depth(engine::Frame& frame);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace engine_gl
