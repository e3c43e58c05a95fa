#include "game/input.h"

#include <array>
#include <cmath>

namespace game {
namespace {

constexpr std::array<const char*, kKeyCount> kNames = {
    "w",  "a",   "s", "d", "space", "shift",  "ctrl",       "f",
    "f1", "f12", "g", "m", "v",     "escape", "mouse_left", "mouse_right"};

std::size_t index(Key k) {
  return static_cast<std::size_t>(k);
}

}  // namespace

const char* key_name(Key key) {
  return kNames[index(key)];
}

std::optional<Key> key_from_name(const std::string& name) {
  for (int i = 0; i < kKeyCount; ++i)
    if (name == kNames[static_cast<std::size_t>(i)]) return static_cast<Key>(i);
  return std::nullopt;
}

void InputState::press(Key k) {
  if (!down_[index(k)]) pressed_[index(k)] = true;
  down_[index(k)] = true;
}

void InputState::release(Key k) {
  down_[index(k)] = false;
}

void InputState::consume() {
  pressed_.reset();
  mouse_px_ = glm::vec2(0.0f);
  scroll_ = 0;
}

Actions map_input(const InputState& in, const Bindings& b) {
  Actions a;
  auto axis = [&](Key plus, Key minus) {
    return (in.down(plus) ? 1.0f : 0.0f) - (in.down(minus) ? 1.0f : 0.0f);
  };
  a.move = {axis(b.right, b.left), axis(b.forward, b.back)};
  const float len = std::sqrt(a.move.x * a.move.x + a.move.y * a.move.y);
  if (len > 1.0f) a.move /= len;  // diagonals are no faster
  a.vertical = axis(b.up, b.down);
  a.sprint = in.down(b.sprint);
  a.aim = in.down(b.aim);
  a.jump = in.pressed(b.up);
  // Screen y grows downwards; moving the mouse up looks up unless inverted.
  const glm::vec2 px = in.mouse_px();
  a.look_deg = {px.x * b.look_deg_per_px, (b.invert_y ? px.y : -px.y) * b.look_deg_per_px};
  a.focus_notches = in.scroll();
  a.toggle_fly = in.pressed(b.toggle_fly);
  a.toggle_ui = in.pressed(b.toggle_ui);
  a.screenshot = in.pressed(b.screenshot);
  a.toggle_path = in.pressed(b.toggle_path);
  a.next_method = in.pressed(b.next_method);
  a.next_view = in.pressed(b.next_view);
  a.release_cursor = in.pressed(b.release_cursor);
  return a;
}

}  // namespace game
