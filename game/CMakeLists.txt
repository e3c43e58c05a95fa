# game: the sample. game_core is everything testable without a window (clock, input mapping,
# movement and collision, aim down sights and focus, scripts, the CPU frame path, the headless
# runner); dofgame adds the GLFW window, the Dear ImGui UI and the iron sights.
add_library(game_core STATIC
  src/clock.cpp
  src/input.cpp
  src/collision.cpp
  src/player.cpp
  src/focus.cpp
  src/script.cpp
  src/game.cpp
  src/headless.cpp
)
target_include_directories(game_core PUBLIC include)
target_link_libraries(game_core PUBLIC engine postfx glm::glm PRIVATE OpenImageIO::OpenImageIO)
