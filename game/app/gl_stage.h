// The GL path's depth of field (postfx_gl: the passes as GL 4.5 compute shaders from the
// shared GLSL) as the frame path's post-FX stage. The renderer stays the software one: the
// GL renderer (engine/gl) is not on main yet.
#pragma once

#include <memory>
#include <string>

#include "game/game.h"

namespace gamewin {

// Null (with the reason in why) when the current context is not GL 4.5 core or the shaders
// do not build.
std::unique_ptr<game::PostFxStage> make_gl_stage(std::string& why);

// A headless GL 4.5 context (EGL) for --headless --path gl; null with the reason in why.
// The context must outlive the stage.
std::shared_ptr<void> make_headless_gl_context(std::string& why);

}  // namespace gamewin
