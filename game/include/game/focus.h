// Aim down sights and focus: the crosshair depth probe, the focus pull, and the state
// machine that narrows the field of view and opens the aperture while aiming.
#pragma once

#include <glm/glm.hpp>

namespace game {

// Focus distance (m) for what the crosshair points at, from a depth buffer (metres along the
// view axis, +inf for sky). Reads a square of (2 radius + 1)^2 pixels around (cx, cy) and
// takes a low percentile of it: a thin object that covers a fair part of the square (a
// column edge, a baluster) wins over the background behind it, while one stray pixel does
// not; sky counts as infinitely far, so a square mostly of sky gives far_focus_m. The result
// is clamped to [min_focus_m, far_focus_m].
inline constexpr int kMaxProbeRadiusPx = 16;  // larger radii read this much
struct ProbeSettings {
  int radius_px = 6;
  float percentile = 0.25f;  // 0 = nearest sample, 0.5 = median
  float min_focus_m = 0.3f;
  float far_focus_m = 200.0f;
};
float probe_focus_depth(const float* depth, int width, int height, long stride, int cx, int cy,
                        const ProbeSettings& settings);

// A focus pull: a critically damped spring on the focus in dioptres (1 / metres), the way a
// lens's focus ring moves, so near-to-far and far-to-near pulls look alike and sky (0 D) is
// an ordinary target. Integrated exactly per step, so for a target held still it approaches
// monotonically; the stiffness is chosen so that after pull_time_s the remaining error is 1 %
// of the step (the spring's (1 + w t) e^{-w t} = 0.01 at w t = 6.64). When the target moves
// mid-pull, the speed carried could pass the new one: the pull stops on it instead, so it
// never overshoots.
class FocusPull {
 public:
  explicit FocusPull(float pull_time_s = 0.35f, float distance_m = 5.0f);
  void reset(float distance_m);
  void set_pull_time(float seconds);
  void update(float target_m, float dt);
  float distance_m() const { return 1.0f / dioptres_; }
  float pull_time_s() const { return pull_time_s_; }

  static constexpr float kResidualAtPullTime = 0.01f;

 private:
  float pull_time_s_;
  float omega_;
  float dioptres_;
  float velocity_ = 0;  // dioptres per second
};

struct AimTuning {
  float hip_fov_y_deg = 60.0f;
  float zoom = 2.0f;               // tan(fov/2) shrinks by this while aiming
  float transition_s = 0.18f;      // raising or lowering the sights
  float hip_f_number = 8.0f;       // a small aperture: most of the scene sharp
  float aim_f_number = 1.4f;       // wide open: the background falls away
  float look_scale_aimed = 0.45f;  // slower mouse look while aiming
  float notch_stops = 0.25f;       // one wheel notch: focus distance x 2^(-0.25) (nearer)
};

// Hip <-> aimed with a blend in 0..1 that moves towards how far the player aims at
// 1 / transition_s: all the way for the button, part of the way for a trigger pulled part of
// the way (the zoom and aperture then stop between hip and aimed).
class AimDownSights {
 public:
  explicit AimDownSights(AimTuning tuning = {}, float pull_time_s = 0.35f,
                         float manual_focus_m = 5.0f);

  // One step: aim 0..1 how far the player aims (the button: 0 or 1; any aim above 0 focuses
  // on the crosshair); crosshair_depth_m what the probe read last frame; focus_notches the
  // wheel (manual focus, only when not aiming).
  void step(float aim, float crosshair_depth_m, float focus_notches, float dt);

  bool aiming() const { return aiming_; }
  float blend() const { return blend_; }  // 0 hip, 1 fully aimed
  float fov_y_rad() const;
  float f_number() const;
  float focus_m() const { return pull_.distance_m(); }
  float target_focus_m() const { return target_m_; }
  float manual_focus_m() const { return manual_m_; }
  void set_manual_focus(float m);
  float look_scale() const;
  AimTuning& tuning() { return tuning_; }
  FocusPull& pull() { return pull_; }
  ProbeSettings& probe() { return probe_; }
  const ProbeSettings& probe() const { return probe_; }

 private:
  AimTuning tuning_;
  FocusPull pull_;
  ProbeSettings probe_;
  float manual_m_;
  float target_m_;
  bool aiming_ = false;
  float blend_ = 0;
};

// Lens focal length (mm) whose vertical field of view on a sensor sensor_width_mm wide at this
// aspect (width / height) is fov_y_rad.
float focal_length_mm(float fov_y_rad, float sensor_width_mm, float aspect);
float fov_y_rad_of(float focal_length_mm, float sensor_width_mm, float aspect);

}  // namespace game
