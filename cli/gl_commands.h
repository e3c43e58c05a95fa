// The GL path from the dof command: dof gl-info, and the --path gl of dof apply and render.
// Compiled in every build; without the GL path (BOKEH_GL=OFF or its packages missing) each says so.
#pragma once

#include <string>

#include "engine/renderer.h"
#include "engine/scene.h"
#include "postfx/dof.h"
#include "postfx/image.h"

namespace dofcli {

// Runs the chain on a headless GL 4.5 context; returns "GL_RENDERER, GL_VERSION" for the
// report. gpu_times: each pass's GPU time (timer queries). Throws RuntimeError (one line) when
// there is no GL, too old a GL, or no GL path in this build.
std::string apply_on_gl(const postfx::DofSettings& settings, const postfx::ConstRgbView& color,
                        postfx::ConstImageView depth, const postfx::RgbView& out,
                        postfx::PassTimes* gpu_times);

// Renders the frame `frames` times with the GL renderer (frame keeps the last) and returns the
// report: GL_RENDERER, GL_VERSION and the median GPU times of the G-buffer and light passes.
// Throws RuntimeError like apply_on_gl.
std::string render_on_gl(const engine::Scene& scene, const engine::Camera& camera,
                         const engine::RenderSettings& settings, int frames, engine::Frame& frame);

}  // namespace dofcli
