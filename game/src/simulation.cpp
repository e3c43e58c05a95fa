// The simulation: the player, input, aim down sights and focus, stepped at a fixed rate; and
// the settings a script may set. The frame path (render, depth of field, tone map) is in
// frame_path.cpp.
#include <algorithm>
#include <string>

#include "game/game.h"

namespace game {

const char* to_string(DebugView v) {
  switch (v) {
    case DebugView::Final: return "final";
    case DebugView::Coc: return "coc";
    case DebugView::Depth: return "depth";
    case DebugView::Sharp: return "sharp";
  }
  return "?";
}

const char* to_string(FramePathKind p) {
  return p == FramePathKind::Cpu ? "cpu" : "gl";
}

void apply_script_settings(const Script& script, GameSettings& s) {
  for (const auto& [name, value] : script.settings) {
    auto positive = [&](float& field) {
      if (!(value > 0)) throw ScriptError(script.name + ": set " + name + " must be > 0");
      field = value;
    };
    if (name == "pull_time")
      positive(s.pull_time_s);
    else if (name == "zoom")
      positive(s.aim.zoom);
    else if (name == "hip_f_number")
      positive(s.aim.hip_f_number);
    else if (name == "aim_f_number")
      positive(s.aim.aim_f_number);
    else if (name == "transition")
      positive(s.aim.transition_s);
    else if (name == "manual_focus")
      positive(s.manual_focus_m);
    else if (name == "fov") {
      if (!(value > 1 && value < 170))
        throw ScriptError(script.name + ": set fov must be 1..170 degrees");
      s.aim.hip_fov_y_deg = value;
    } else if (name == "aperture_blades") {
      if (value != 0 && !(value >= 3 && value <= 16 && value == std::floor(value)))
        throw ScriptError(script.name + ": set aperture_blades must be 0 or 3..16");
      s.aperture.blades = static_cast<int>(value);
    } else if (name == "aperture_rotation") {
      s.aperture.rotation_deg = value;
    } else if (name == "aperture_ratio") {
      if (!(value >= 1 && value <= 4))
        throw ScriptError(script.name + ": set aperture_ratio must be 1..4");
      s.aperture.ratio = value;
    } else {
      throw ScriptError(script.name + ": unknown setting '" + name +
                        "' (pull_time, zoom, hip_f_number, aim_f_number, transition, "
                        "manual_focus, fov, aperture_blades, aperture_rotation, aperture_ratio)");
    }
  }
}

Game::Game(const engine::Scene& scene, const GameSettings& settings)
    : settings_(settings),
      world_(scene),
      ads_(settings.aim, settings.pull_time_s, settings.manual_focus_m),
      clock_(1.0 / settings.sim_hz),
      crosshair_m_(settings.manual_focus_m) {
  if (scene.camera) {
    player_ = Player(scene.camera->position, scene.camera->forward);
  } else {
    player_ = Player(glm::vec3(0, 1.65f, 0), glm::vec3(0, 0, -1));
  }
  // Walking needs ground: with nothing within 10 m under the camera, fly instead of falling;
  // a camera lower than a standing eye (a tabletop shot) becomes one standing under it.
  const float r = player_.tuning().radius, eye_height = player_.tuning().eye_height;
  const glm::vec3 eye = player_.eye();
  const float drop = world_.drop_distance(eye, r, 10.0f);
  if (drop >= 10.0f) {
    player_.set_flying(true);
  } else if (drop + r < eye_height) {
    const float ground = eye.y - drop - r;
    player_.set_pose({eye.x, ground + eye_height, eye.z}, player_.yaw_deg(), player_.pitch_deg());
  }
}

void Game::advance(double elapsed_s, InputState& input, ScriptPlayer* script) {
  if (script) {  // the path's pose now, so a frame drawn before any step sees it too
    ScriptPose pose;
    if (script_pose_at(script->script(), clock_.sim_time_s(), pose))
      player_.set_pose(pose.eye, pose.yaw_deg, pose.pitch_deg);
  }
  const int steps = clock_.advance(elapsed_s);
  for (int i = 0; i < steps; ++i) {
    const double step_end = clock_.sim_time_s() - (steps - i - 1) * clock_.step_s();
    if (script) requests_.screenshots += script->feed(step_end, input);
    step(map_input(input, settings_.bindings, static_cast<float>(clock_.step_s())));
    input.consume();
    if (script) {
      // The path owns the camera while it lasts; events (aim, scroll, keys) still apply.
      ScriptPose pose;
      if (script_pose_at(script->script(), step_end, pose))
        player_.set_pose(pose.eye, pose.yaw_deg, pose.pitch_deg);
    }
  }
}

void Game::step(const Actions& a) {
  const float dt = static_cast<float>(clock_.step_s());
  player_.step(a, dt, world_, ads_.look_scale());
  // The panel edits settings_ while playing; the window's size may change too.
  ads_.tuning() = settings_.aim;
  ads_.pull().set_pull_time(settings_.pull_time_s);
  // The probe's square covers about 2 % of the image height, whatever the resolution.
  ads_.probe().radius_px = std::clamp(settings_.height / 100, 2, 16);
  ads_.step(a.aim, crosshair_m_, a.focus_notches, dt);
  if (a.screenshot) ++requests_.screenshots;
  requests_.toggle_ui |= a.toggle_ui;
  requests_.toggle_path |= a.toggle_path;
  requests_.next_method |= a.next_method;
  requests_.next_view |= a.next_view;
  requests_.release_cursor |= a.release_cursor;
}

Requests Game::take_requests() {
  Requests r = requests_;
  requests_ = {};
  return r;
}

engine::Camera Game::camera() const {
  engine::Camera c;
  c.position = player_.eye();
  c.forward = player_.forward();
  c.up = player_.up();
  c.yfov = ads_.fov_y_rad();
  c.aspect = static_cast<float>(settings_.width) / static_cast<float>(settings_.height);
  c.znear = 0.05f;
  return c;
}

float Game::focal_length_mm() const {
  return game::focal_length_mm(ads_.fov_y_rad(), settings_.sensor_width_mm,
                               static_cast<float>(settings_.width) / settings_.height);
}

postfx::CocSettings Game::coc() const {
  postfx::CocSettings c;
  c.model = postfx::CocModelKind::ThinLens;
  c.lens.focal_length_mm = focal_length_mm();
  c.lens.f_number = ads_.f_number();
  c.lens.sensor_width_mm = settings_.sensor_width_mm;
  // The thin lens needs the focus beyond the focal length; a few cm more is always true here.
  c.lens.focus_m = std::max(ads_.focus_m(), c.lens.focal_length_mm * 1e-3f + 0.05f);
  c.max_coc_px = settings_.max_coc_px;
  c.lens.aperture = settings_.aperture;
  return c;
}

}  // namespace game
