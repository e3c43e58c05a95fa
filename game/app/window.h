// The windowed game: GLFW window and input, the frame shown through one texture, Dear ImGui
// panel, iron sights, screenshots.
#pragma once

#include <string>

#include "engine/scene.h"
#include "game/game.h"
#include "game/script.h"

namespace gamewin {

struct WindowOptions {
  bool vsync = false;
  std::string screenshot_path;  // empty: out/screenshot_<n>.png
};

// False (with the reason) when no window can be opened: no DISPLAY, or GLFW cannot start.
bool display_available(std::string& why);

// Plays until the window closes (or a script's end). Returns the exit status.
int run_window(const engine::Scene& scene, const game::GameSettings& settings,
               const game::Script* script, const WindowOptions& options);

}  // namespace gamewin
