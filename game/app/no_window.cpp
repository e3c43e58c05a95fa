// dofgame built without GLFW, Dear ImGui or epoxy (their packages missing at configure time):
// every run is headless, and saying so is the whole job here.
#include "window.h"

namespace gamewin {

bool display_available(std::string& why) {
  why = "this dofgame was built without GLFW, Dear ImGui and epoxy (scripts/deps.sh)";
  return false;
}

int run_window(const engine::Scene&, const game::GameSettings&, const game::Script*,
               const WindowOptions&) {
  return 1;
}

}  // namespace gamewin
