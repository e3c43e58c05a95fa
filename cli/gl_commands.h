// The GL path from the dof command: dof gl-info, and the --path gl of dof apply. Compiled in
// every build; without the GL path (BOKEH_GL=OFF or its packages missing) each says so.
#pragma once

#include <string>

#include "postfx/dof.h"
#include "postfx/image.h"

namespace dofcli {

// Runs the chain on a headless GL 4.5 context; returns "GL_RENDERER, GL_VERSION" for the
// report. gpu_times: each pass's GPU time (timer queries). Throws RuntimeError (one line) when
// there is no GL, too old a GL, or no GL path in this build.
std::string apply_on_gl(const postfx::DofSettings& settings, const postfx::ConstRgbView& color,
                        postfx::ConstImageView depth, const postfx::RgbView& out,
                        postfx::PassTimes* gpu_times);

}  // namespace dofcli
