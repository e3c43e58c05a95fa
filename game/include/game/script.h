// Scripted runs: a camera path and input events in a small line-based text format, so the
// same game can play itself headless (frames + timings) or in a window (the CI smoke test).
//
//   # comment                          blank lines and # comments are ignored
//   fps 30                             frames per simulated second in a headless run (1..240)
//   duration 4.5                       simulated seconds (default: the last time + 0.5)
//   set pull_time 0.3                  tuning: pull_time, zoom, hip_f_number, aim_f_number,
//                                      fov, manual_focus, transition
//   at 0   pose X Y Z yaw DEG pitch DEG   eye position (m) and view; or ... look X Y Z
//   at 0.5 press mouse_right           key or button down (names: w a s d space shift ctrl
//   at 2   release mouse_right         f f1 f12 g m v escape mouse_left mouse_right; the
//                                      gamepad's pad_a pad_b pad_x pad_y pad_lb pad_rb
//                                      pad_back pad_start pad_ls pad_rs (sticks pressed in)
//                                      pad_up pad_right pad_down pad_left (d-pad))
//   at 1   mouse DX DY                 mouse motion, pixels (+x right, +y down)
//   at 3   scroll N                    wheel notches (+ focuses nearer)
//   at 1   axis left_y -1              a gamepad axis, held until set again: left_x left_y
//                                      right_x right_y -1..1 (+x right, +y down: pushed
//                                      forward is -1), left_trigger right_trigger 0..1
//   at 3.5 screenshot                  save a screenshot (windowed runs; headless saves all)
//
// Poses are keyframes: between two the eye and view are interpolated linearly. From the first
// to the last the camera follows the path; before and after it the player moves freely (to
// place the player once, give the same pose at two close times).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "game/input.h"

namespace game {

// "FILE:LINE: what is wrong" (or "FILE: ..." for the whole file).
class ScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScriptPose {
  double t = 0;
  glm::vec3 eye{0.0f};
  float yaw_deg = 0, pitch_deg = 0;
};

struct ScriptEvent {
  enum class Type { Press, Release, Mouse, Scroll, Screenshot, Axis };
  double t = 0;
  Type type = Type::Press;
  Key key = Key::W;
  glm::vec2 value{0.0f};  // mouse: pixels; scroll: x = notches; axis: x = its value
  Axis axis = Axis::LeftX;
};

struct Script {
  std::string name;
  double fps = 30;
  double duration_s = 0;
  std::vector<ScriptPose> poses;    // sorted by time
  std::vector<ScriptEvent> events;  // sorted by time (stable: file order within a time)
  std::vector<std::pair<std::string, float>> settings;
};

Script parse_script(const std::string& text, const std::string& name);
Script load_script(const std::string& path);  // ScriptError when unreadable or malformed

// The pose the path gives at time t, if t is within [first pose, last pose].
bool script_pose_at(const Script& script, double t, ScriptPose& pose);

// Replays a script's events into an InputState, step by step.
class ScriptPlayer {
 public:
  explicit ScriptPlayer(const Script& script) : script_(&script) {}
  // Feeds the events before t1 not fed yet; returns how many screenshots were asked for.
  int feed(double t1, InputState& input);
  bool finished(double t) const { return t >= script_->duration_s; }
  const Script& script() const { return *script_; }

 private:
  const Script* script_;
  std::size_t next_ = 0;
};

}  // namespace game
