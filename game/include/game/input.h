// Input: the raw state of keys, buttons, mouse and wheel (from GLFW or a script), and the
// mapping from it to what the player means (actions). Nothing here knows about windows.
#pragma once

#include <bitset>
#include <optional>
#include <string>

#include <glm/glm.hpp>

namespace game {

enum class Key {
  W,
  A,
  S,
  D,
  Space,
  Shift,
  Ctrl,
  F,
  F1,
  F12,
  G,
  M,
  V,
  Escape,
  MouseLeft,
  MouseRight,
  Count
};
inline constexpr int kKeyCount = static_cast<int>(Key::Count);

// Script names: "w", "space", "mouse_right", ... (lower case).
const char* key_name(Key key);
std::optional<Key> key_from_name(const std::string& name);

// What the devices did since the last simulation step.
class InputState {
 public:
  void press(Key k);
  void release(Key k);
  bool down(Key k) const { return down_[static_cast<std::size_t>(k)]; }
  bool pressed(Key k) const { return pressed_[static_cast<std::size_t>(k)]; }  // went down
  void add_mouse(glm::vec2 delta_px) { mouse_px_ += delta_px; }
  void add_scroll(float notches) { scroll_ += notches; }
  glm::vec2 mouse_px() const { return mouse_px_; }
  float scroll() const { return scroll_; }
  // After a step has read it: edges, mouse motion and wheel are consumed; held keys stay.
  void consume();

 private:
  std::bitset<kKeyCount> down_, pressed_;
  glm::vec2 mouse_px_{0.0f};
  float scroll_ = 0;
};

// Which key does what. Mouse motion is look; the wheel is manual focus.
struct Bindings {
  Key forward = Key::W, back = Key::S, left = Key::A, right = Key::D;
  Key up = Key::Space;  // fly up; jump when walking
  Key down = Key::Ctrl;
  Key sprint = Key::Shift;
  Key aim = Key::MouseRight;
  Key toggle_fly = Key::F;
  Key toggle_ui = Key::F1;
  Key screenshot = Key::F12;
  Key toggle_path = Key::G;  // CPU or GL frame path
  Key next_method = Key::M;
  Key next_view = Key::V;  // final, CoC, depth
  Key release_cursor =
      Key::Escape;  // give the mouse back to the UI (click the scene to look again)
  float look_deg_per_px = 0.12f;
  bool invert_y = false;
};

struct Actions {
  glm::vec2 move{0.0f};  // x: right, y: forward; length <= 1
  float vertical = 0;    // +1 up, -1 down (fly)
  bool sprint = false;
  bool aim = false;
  bool jump = false;         // went down this step
  glm::vec2 look_deg{0.0f};  // x: yaw to the right, y: pitch up
  float focus_notches = 0;   // wheel: + focuses nearer
  bool toggle_fly = false, toggle_ui = false, screenshot = false, toggle_path = false,
       next_method = false, next_view = false, release_cursor = false;
};

Actions map_input(const InputState& input, const Bindings& bindings);

}  // namespace game
