// Fuzz target: the game's script parser (game::parse_script) and the player over what it
// accepts. A ScriptError is the expected answer to a bad script.
#include <cstdint>
#include <string>

#include "game/script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const game::Script script = game::parse_script(text, "fuzz.txt");
    game::ScriptPose pose;
    game::script_pose_at(script, 0.5 * script.duration_s, pose);
    game::InputState input;
    game::ScriptPlayer player(script);
    player.feed(script.duration_s + 1.0, input);
  } catch (const game::ScriptError&) {
  }
  return 0;
}
