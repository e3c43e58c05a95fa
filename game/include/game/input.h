// Input: the raw state of keys, buttons, mouse, wheel and gamepad (from GLFW or a script), and
// the mapping from it to what the player means (actions). Nothing here knows about windows.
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
  // Gamepad buttons, in the Xbox layout GLFW's gamepad API maps every pad to.
  PadA,
  PadB,
  PadX,
  PadY,
  PadLeftBumper,
  PadRightBumper,
  PadBack,
  PadStart,
  PadLeftStick,  // the stick pressed in
  PadRightStick,
  PadUp,  // the d-pad
  PadRight,
  PadDown,
  PadLeft,
  Count
};
inline constexpr int kKeyCount = static_cast<int>(Key::Count);

// Script names: "w", "space", "mouse_right", "pad_a", "pad_rb", ... (lower case).
const char* key_name(Key key);
std::optional<Key> key_from_name(const std::string& name);
// All the names, for messages: "w a s d ... pad_left".
std::string key_names();

// A gamepad's analogue axes. Sticks run -1..1 with x to the right and y down (GLFW's
// convention: pushed forward is y = -1); triggers 0 (released) .. 1 (pulled all the way).
enum class Axis { LeftX, LeftY, RightX, RightY, LeftTrigger, RightTrigger, Count };
inline constexpr int kAxisCount = static_cast<int>(Axis::Count);
const char* axis_name(Axis axis);  // "left_x", ..., "right_trigger"
std::optional<Axis> axis_from_name(const std::string& name);

// What the devices did since the last simulation step.
class InputState {
 public:
  void press(Key k);
  void release(Key k);
  bool down(Key k) const { return down_[static_cast<std::size_t>(k)]; }
  bool pressed(Key k) const { return pressed_[static_cast<std::size_t>(k)]; }  // went down
  void add_mouse(glm::vec2 delta_px) { mouse_px_ += delta_px; }
  void add_scroll(float notches) { scroll_ += notches; }
  // An axis holds its value until set again (clamped to its range; not a number counts as 0).
  void set_axis(Axis a, float value);
  glm::vec2 mouse_px() const { return mouse_px_; }
  float scroll() const { return scroll_; }
  float axis(Axis a) const { return axes_[static_cast<std::size_t>(a)]; }
  glm::vec2 left_stick() const { return {axis(Axis::LeftX), axis(Axis::LeftY)}; }
  glm::vec2 right_stick() const { return {axis(Axis::RightX), axis(Axis::RightY)}; }
  // After a step has read it: edges, mouse motion and wheel are consumed; held keys and axes
  // stay.
  void consume();

 private:
  std::bitset<kKeyCount> down_, pressed_;
  glm::vec2 mouse_px_{0.0f};
  float scroll_ = 0;
  float axes_[kAxisCount] = {};
};

// What a stick's deflection does: nothing inside a radial dead zone (a stick at rest never
// reads exactly 0), then the rest of the travel rescaled to 0..1 and raised to `exponent`
// (1: linear; 2: fine control near the centre and full speed at the rim), the direction kept.
// The length of the result is at most 1.
glm::vec2 stick_response(glm::vec2 raw, float dead_zone, float exponent);
// A trigger's pull, 0 below its dead zone (a trigger at rest is not aiming) and the pull
// itself above it: the sights come up as far as the trigger is pulled (0.5: half way).
float trigger_response(float raw, float dead_zone);

// The gamepad's layout: left stick move, right stick look, left trigger aim (how far it is
// pulled is how far the sights come up), right bumper held: the right stick's up and down
// focus by hand (as the wheel) instead of looking; the buttons do what the keys do.
struct PadBindings {
  Key up = Key::PadA;  // jump; fly up
  Key down = Key::PadB;
  Key sprint = Key::PadLeftStick;
  Key manual_focus = Key::PadRightBumper;
  Key toggle_fly = Key::PadY;
  Key next_method = Key::PadX;
  Key next_view = Key::PadUp;
  Key toggle_path = Key::PadRight;
  Key toggle_ui = Key::PadStart;
  Key screenshot = Key::PadBack;
  float dead_zone = 0.15f;        // of either stick's travel
  float look_exponent = 2.0f;     // the right stick's response curve
  float look_deg_per_s = 180.0f;  // the right stick at its rim (before aiming slows it)
  float trigger_dead_zone = 0.05f;
  float focus_notches_per_s = 8;  // manual focus with the stick at its rim: 2 stops a second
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
  bool invert_y = false;  // mouse and right stick
  PadBindings pad;
};

struct Actions {
  glm::vec2 move{0.0f};  // x: right, y: forward; length <= 1
  float vertical = 0;    // +1 up, -1 down (fly)
  bool sprint = false;
  float aim = 0;             // 0 hip .. 1 fully aimed: the button is 1, the trigger how far
  bool jump = false;         // went down this step
  glm::vec2 look_deg{0.0f};  // x: yaw to the right, y: pitch up
  float focus_notches = 0;   // wheel (or bumper + stick): + focuses nearer
  bool toggle_fly = false, toggle_ui = false, screenshot = false, toggle_path = false,
       next_method = false, next_view = false, release_cursor = false;
};

// step_s: the simulation step the actions are for (a stick is a rate: degrees per second).
Actions map_input(const InputState& input, const Bindings& bindings, float step_s);

}  // namespace game
