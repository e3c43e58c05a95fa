// The GL path as the frame path's stage: the scene drawn by engine_gl (GL's rasteriser into a
// G-buffer, the light pass as a compute shader) and the depth of field by postfx_gl (the
// passes as GL 4.5 compute shaders), both from the same GLSL as the CPU path. The renderer's
// textures go straight into the depth of field; the depth (for the probe) and the final image
// (for the tone map and screenshots) come back to the CPU.
#pragma once

#include <memory>
#include <string>

#include "game/game.h"

namespace gamewin {

// Null (with the reason in why) when the current context is not GL 4.5 core or the shaders
// do not build.
// The scene must outlive the stage.
std::unique_ptr<game::PostFxStage> make_gl_stage(const engine::Scene& scene, std::string& why);

// A headless GL 4.5 context (EGL) for --headless --path gl; null with the reason in why.
// The context must outlive the stage.
std::shared_ptr<void> make_headless_gl_context(std::string& why);

}  // namespace gamewin
