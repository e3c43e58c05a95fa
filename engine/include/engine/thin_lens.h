// The thin-lens ground truth: the accumulation-buffer method. The scene is rendered from K
// points stratified over the aperture (its disc or polygon, as Cycles samples them), each with the
// frustum sheared so the focus plane stays fixed and a sub-pixel jitter, and the renders are
// averaged in linear HDR.
#pragma once

#include <functional>
#include <vector>

#include "base/export.h"
#include "base/lens.h"
#include "engine/renderer.h"

namespace engine {

struct ThinLensSettings {
  // The lens postfx and the evaluation use. Its sensor_width_mm is not read: the camera's
  // yfov frames the image. A pinhole gives jittered pinhole renders (anti-aliasing only).
  base::ThinLens lens;
  int samples = 256;  // rounded up to a square number (a stratified grid)
};

// The lens offsets (metres, camera right/up) and pixel jitters of the samples, in order.
// The aperture radius is f / (2 N), as Blender Cycles takes it: with the frustum sheared so
// the plane at the focus distance stays put, a point's disc is A f |S2 - S1| / (S2 S1) at the
// pinhole camera's framing (base/lens.h derives it), the CoC postfx computes.
struct LensSample {
  glm::vec2 offset, jitter;
};
BOKEH_API std::vector<LensSample> thin_lens_samples(const ThinLensSettings& lens);

// Renders and averages; frame receives the mean colour and the pinhole depth (the centre of
// the lens, no jitter). progress(done, total) is called after each sample, if given.
BOKEH_API void render_thin_lens(Renderer& renderer, const Camera& camera,
                                const RenderSettings& settings, const ThinLensSettings& lens,
                                Frame& frame, const std::function<void(int, int)>& progress = {});

}  // namespace engine
