// The tile-based software deferred renderer: a Scene and a Camera in, linear HDR colour and
// linear depth in metres out, as planar float32 images that postfx reads without a copy.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "base/export.h"
#include "base/image.h"
#include "engine/scene.h"

namespace engine {

enum class Shading {
  Lit,     // G-buffer then Lambert + Blinn-Phong, punctual lights, hemispheric ambient, sky
  Unlit,   // base colour + emissive, no lighting (to compare with other renderers)
  Depth,   // linear depth as grey: 1 / (1 + depth)
  Normal,  // world-space normal mapped to 0..1
};

// The light that is not in the glTF file: hemispheric ambient and the sky behind everything.
struct Environment {
  glm::vec3 sky_zenith{0.20f, 0.35f, 0.75f};   // linear radiance straight up
  glm::vec3 sky_horizon{0.75f, 0.80f, 0.90f};  // linear radiance at the horizon
  glm::vec3 ground{0.30f, 0.27f, 0.24f};       // ambient from below
  float ambient = 0.35f;                       // scale of the hemispheric ambient term
  float exposure = 1.0f;                       // multiplies every light's intensity
};

struct RenderSettings {
  int width = 1280;
  int height = 720;
  Shading shading = Shading::Lit;
  Environment environment;
  // For the thin-lens ground truth, which averages renders over the aperture: the eye moved
  // by lens_offset (metres, along the camera's right and up) with the frustum sheared so the
  // plane at focus_distance (metres; 0: no shear) projects exactly as from the centre, and
  // the image moved by jitter (pixels, +x right, +y down). Depth stays the distance along
  // the view axis from the camera's plane.
  glm::vec2 lens_offset{0.0f};
  float focus_distance = 0.0f;
  glm::vec2 jitter{0.0f};
};

// Planar float32 frame; rows padded to base::kRowAlignFloats. depth is metres along the view
// axis, +inf where only sky is seen.
class BOKEH_API Frame {
 public:
  Frame() = default;
  Frame(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  std::ptrdiff_t stride() const { return stride_; }  // in floats
  float* plane(int i) { return planes_[static_cast<std::size_t>(i)].data(); }
  const float* plane(int i) const { return planes_[static_cast<std::size_t>(i)].data(); }
  float* red() { return plane(0); }
  float* green() { return plane(1); }
  float* blue() { return plane(2); }
  float* depth() { return plane(3); }
  const float* red() const { return plane(0); }
  const float* green() const { return plane(1); }
  const float* blue() const { return plane(2); }
  const float* depth() const { return plane(3); }
  // The planes as image views, without a copy: what postfx reads.
  base::ConstImageView plane_view(int i) const { return {plane(i), width_, height_, stride_}; }
  base::ConstRgbView color() const {
    return base::ConstRgbView({plane_view(0), plane_view(1), plane_view(2)});
  }
  base::ConstImageView depth_view() const { return plane_view(3); }

 private:
  int width_ = 0, height_ = 0;
  std::ptrdiff_t stride_ = 0;
  std::vector<float> planes_[4];
};

// Where the time of the last frame went, in milliseconds, and what was drawn.
struct RenderStats {
  double setup_ms = 0;                   // transform, clip, cull, triangle set-up and binning
  double raster_ms = 0;                  // coverage, depth and G-buffer per tile
  double light_ms = 0;                   // the light pass per tile
  std::size_t triangles_in = 0;          // in the scene
  std::size_t triangles_setup = 0;       // after culling and clipping (clipped pieces counted)
  std::size_t triangles_box_culled = 0;  // rejected with their mesh's or cluster's box
  std::size_t tiles = 0;
};

class BOKEH_API Renderer {
 public:
  // threads <= 0: one per hardware thread. Decodes textures and builds their mipmaps once.
  // The scene is read, not copied: it must outlive the renderer and not change under it.
  Renderer(const Scene& scene, int threads);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one frame; frame is resized to settings' size. The result does not depend on
  // the thread count.
  void render(const Camera& camera, const RenderSettings& settings, Frame& frame);
  const RenderStats& stats() const { return stats_; }
  int threads() const;
  const Scene& scene() const;  // the scene it draws

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderStats stats_;
};

// A camera looking from position at target; yfov in radians.
BOKEH_API Camera look_at(const glm::vec3& position, const glm::vec3& target, const glm::vec3& up,
                         float yfov);

}  // namespace engine
