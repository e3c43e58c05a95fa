// dofgame built without the GL path (BOKEH_GL off, or its packages missing): only the CPU
// frame path exists, and the switch says why.
#include "gl_stage.h"

namespace gamewin {

std::unique_ptr<game::PostFxStage> make_gl_stage(const engine::Scene&, std::string& why) {
  why = "this build has no GL path (configure with -DBOKEH_GL=ON and the GL packages)";
  return nullptr;
}

std::shared_ptr<void> make_headless_gl_context(std::string& why) {
  why = "this build has no GL path (configure with -DBOKEH_GL=ON and the GL packages)";
  return nullptr;
}

}  // namespace gamewin
