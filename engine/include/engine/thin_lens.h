// The thin-lens ground truth: the accumulation-buffer method. The scene is rendered from K
// points over the aperture (its disc or polygon, as Cycles samples them), each with the
// frustum sheared so the focus plane stays fixed and a sub-pixel jitter, and the renders are
// averaged in linear HDR. The points come in a progressive order (a scrambled Sobol
// sequence): the first 2^m of them are stratified over the aperture, and over the pixel for
// the jitter, in every way 2^m points can be.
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
  int samples = 256;  // any count; a power of 2 is a stratified set (see thin_lens_samples)
  // Which scrambling of the sequence: 0 is the truth's own; another gives samples independent
  // of it (a reference that shares none of the truth's samples, for convergence checks).
  unsigned sequence = 0;
};

// The lens offsets (metres, camera right/up) and pixel jitters of the samples, in order: the
// first n of a longer list are the list of n (so a truth of 2K samples holds the K of the
// truth of K), and for n = 2^m both the aperture points (aperture_uv, in the unit square the
// aperture is mapped from) and the jitters are (0,m,2)-nets: every box of the unit square of
// area 1/n whose sides are powers of 1/2 holds exactly one.
// The aperture radius is f / (2 N), as Blender Cycles takes it: with the frustum sheared so
// the plane at the focus distance stays put, a point's disc is A f |S2 - S1| / (S2 S1) at the
// pinhole camera's framing (base/lens.h derives it), the CoC postfx computes.
struct LensSample {
  glm::vec2 offset, jitter;  // jitter in [-0.5, 0.5)^2 pixels
  glm::vec2 aperture_uv;     // in [0, 1)^2: mapped onto the aperture (concentric disc, polygon)
};
BOKEH_API std::vector<LensSample> thin_lens_samples(const ThinLensSettings& lens);

// Renders and averages; frame receives the mean colour and the pinhole depth (the centre of
// the lens, no jitter). With a renderer of T > 1 threads, T samples render at once, each on
// a one-thread renderer of the same scene (a render's own phases scale less well than that);
// the sum is taken in sample order whatever T, so the result does not depend on it.
// progress(done, total) is called on the calling thread as samples complete, if given.
BOKEH_API void render_thin_lens(Renderer& renderer, const Camera& camera,
                                const RenderSettings& settings, const ThinLensSettings& lens,
                                Frame& frame, const std::function<void(int, int)>& progress = {});

}  // namespace engine
