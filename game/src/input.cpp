#include "game/input.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace game {
namespace {

constexpr std::array<const char*, kKeyCount> kNames = {
    "w",      "a",      "s",      "d",         "space",    "shift",   "ctrl",       "f",
    "f1",     "f12",    "g",      "m",         "v",        "escape",  "mouse_left", "mouse_right",
    "pad_a",  "pad_b",  "pad_x",  "pad_y",     "pad_lb",   "pad_rb",  "pad_back",   "pad_start",
    "pad_ls", "pad_rs", "pad_up", "pad_right", "pad_down", "pad_left"};

constexpr std::array<const char*, kAxisCount> kAxisNames = {
    "left_x", "left_y", "right_x", "right_y", "left_trigger", "right_trigger"};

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

std::string key_names() {
  std::string out;
  for (const char* n : kNames) out += std::string(out.empty() ? "" : " ") + n;
  return out;
}

const char* axis_name(Axis axis) {
  return kAxisNames[static_cast<std::size_t>(axis)];
}

std::optional<Axis> axis_from_name(const std::string& name) {
  for (int i = 0; i < kAxisCount; ++i)
    if (name == kAxisNames[static_cast<std::size_t>(i)]) return static_cast<Axis>(i);
  return std::nullopt;
}

void InputState::set_axis(Axis a, float value) {
  const bool trigger = a == Axis::LeftTrigger || a == Axis::RightTrigger;
  axes_[static_cast<std::size_t>(a)] =
      std::isnan(value) ? 0.0f : std::clamp(value, trigger ? 0.0f : -1.0f, 1.0f);
}

glm::vec2 stick_response(glm::vec2 raw, float dead_zone, float exponent) {
  const float len = std::sqrt(raw.x * raw.x + raw.y * raw.y);
  // Radial, not per axis: a per-axis dead zone would snap a diagonal push to the axes.
  if (!(len > dead_zone)) return glm::vec2(0.0f);
  const float travel = std::min((len - dead_zone) / std::max(1.0f - dead_zone, 1e-6f), 1.0f);
  return raw * (std::pow(travel, exponent) / len);
}

float trigger_response(float raw, float dead_zone) {
  return raw > dead_zone ? std::min(raw, 1.0f) : 0.0f;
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

Actions map_input(const InputState& in, const Bindings& b, float step_s) {
  const PadBindings& pad = b.pad;
  Actions a;
  auto axis = [&](Key plus, Key minus) {
    return (in.down(plus) ? 1.0f : 0.0f) - (in.down(minus) ? 1.0f : 0.0f);
  };
  // Keys and the left stick add up (stick forward is y = -1); diagonals are no faster.
  const glm::vec2 stick = stick_response(in.left_stick(), pad.dead_zone, 1.0f);
  a.move = glm::vec2(axis(b.right, b.left), axis(b.forward, b.back)) + glm::vec2(stick.x, -stick.y);
  const float len = std::sqrt(a.move.x * a.move.x + a.move.y * a.move.y);
  if (len > 1.0f) a.move /= len;
  a.vertical = std::clamp(axis(b.up, b.down) + axis(pad.up, pad.down), -1.0f, 1.0f);
  a.sprint = in.down(b.sprint) || in.down(pad.sprint);
  a.aim = std::max(in.down(b.aim) ? 1.0f : 0.0f,
                   trigger_response(in.axis(Axis::LeftTrigger), pad.trigger_dead_zone));
  a.jump = in.pressed(b.up) || in.pressed(pad.up);
  // Screen y grows downwards, as a stick's; moving the mouse up looks up unless inverted.
  const float y_sign = b.invert_y ? 1.0f : -1.0f;
  const glm::vec2 px = in.mouse_px();
  a.look_deg = glm::vec2(px.x, y_sign * px.y) * b.look_deg_per_px;
  a.focus_notches = in.scroll();
  if (in.down(pad.manual_focus)) {
    // The bumper turns the right stick into the wheel: up focuses nearer, at a rate; its
    // sideways travel does nothing.
    const float up = -stick_response({0.0f, in.axis(Axis::RightY)}, pad.dead_zone, 1.0f).y;
    a.focus_notches += up * pad.focus_notches_per_s * step_s;
  } else {
    const glm::vec2 r = stick_response(in.right_stick(), pad.dead_zone, pad.look_exponent);
    a.look_deg += glm::vec2(r.x, y_sign * r.y) * (pad.look_deg_per_s * step_s);
  }
  auto pressed = [&](Key key, Key pad_button) { return in.pressed(key) || in.pressed(pad_button); };
  a.toggle_fly = pressed(b.toggle_fly, pad.toggle_fly);
  a.toggle_ui = pressed(b.toggle_ui, pad.toggle_ui);
  a.screenshot = pressed(b.screenshot, pad.screenshot);
  a.toggle_path = pressed(b.toggle_path, pad.toggle_path);
  a.next_method = pressed(b.next_method, pad.next_method);
  a.next_view = pressed(b.next_view, pad.next_view);
  a.release_cursor = in.pressed(b.release_cursor);
  return a;
}

}  // namespace game
