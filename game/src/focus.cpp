#include "game/focus.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace game {

float probe_focus_depth(const float* depth, int width, int height, long stride, int cx, int cy,
                        const ProbeSettings& s) {
  // At most (2 * 16 + 1)^2 samples, on the stack: the probe runs every frame.
  constexpr int kMaxRadius = kMaxProbeRadiusPx;
  std::array<float, (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)> samples;
  const int r = std::clamp(s.radius_px, 0, kMaxRadius);
  int n = 0;
  for (int y = cy - r; y <= cy + r; ++y) {
    if (y < 0 || y >= height) continue;
    for (int x = cx - r; x <= cx + r; ++x) {
      if (x < 0 || x >= width) continue;
      const float d = depth[static_cast<long>(y) * stride + x];
      // Sky (+inf) and anything unusable count as infinitely far.
      samples[static_cast<std::size_t>(n++)] =
          std::isfinite(d) && d > 0 ? d : std::numeric_limits<float>::infinity();
    }
  }
  if (n == 0) return s.far_focus_m;
  const int k =
      std::clamp(static_cast<int>(std::floor(s.percentile * static_cast<float>(n - 1))), 0, n - 1);
  std::nth_element(samples.begin(), samples.begin() + k, samples.begin() + n);
  const float d = samples[static_cast<std::size_t>(k)];
  return std::clamp(d, s.min_focus_m, s.far_focus_m);
}

FocusPull::FocusPull(float pull_time_s, float distance_m)
    : pull_time_s_(pull_time_s), omega_(0), dioptres_(1.0f / distance_m) {
  set_pull_time(pull_time_s);
}

void FocusPull::reset(float distance_m) {
  dioptres_ = 1.0f / distance_m;
  velocity_ = 0;
}

void FocusPull::set_pull_time(float seconds) {
  pull_time_s_ = std::max(seconds, 1e-3f);
  // (1 + x) e^{-x} = 0.01 at x = 6.6384.
  omega_ = 6.6384f / pull_time_s_;
}

void FocusPull::update(float target_m, float dt) {
  // Exact solution of e'' = -2 w e' - w^2 e over dt for the error e = x - target.
  const float target = 1.0f / target_m;
  const float e = dioptres_ - target;
  const float decay = std::exp(-omega_ * dt);
  const float tmp = (velocity_ + omega_ * e) * dt;
  velocity_ = (velocity_ - omega_ * tmp) * decay;
  const float next_e = (e + tmp) * decay;
  // Speed carried from an earlier target (the crosshair swept on mid-pull) could take the
  // spring past this one; a focus pull that passes its mark looks wrong, so stop on it.
  if (next_e * e < 0) {
    dioptres_ = target;
    velocity_ = 0;
  } else {
    dioptres_ = target + next_e;
  }
  // Never past infinity: a distance stays positive and finite.
  dioptres_ = std::max(dioptres_, 1e-6f);
}

AimDownSights::AimDownSights(AimTuning tuning, float pull_time_s, float manual_focus_m)
    : tuning_(tuning),
      pull_(pull_time_s, manual_focus_m),
      manual_m_(manual_focus_m),
      target_m_(manual_focus_m) {}

void AimDownSights::set_manual_focus(float m) {
  manual_m_ = std::clamp(m, probe_.min_focus_m, probe_.far_focus_m);
}

void AimDownSights::step(float aim, float crosshair_depth_m, float focus_notches, float dt) {
  aim = std::isnan(aim) ? 0.0f : std::clamp(aim, 0.0f, 1.0f);
  const bool aiming = aim > 0;
  aiming_ = aiming;
  const float rate = dt / std::max(tuning_.transition_s, 1e-3f);
  blend_ = aim > blend_ ? std::min(blend_ + rate, aim) : std::max(blend_ - rate, aim);
  if (!aiming && focus_notches != 0)
    set_manual_focus(manual_m_ * std::exp2(-focus_notches * tuning_.notch_stops));
  target_m_ =
      aiming ? std::clamp(crosshair_depth_m, probe_.min_focus_m, probe_.far_focus_m) : manual_m_;
  pull_.update(target_m_, dt);
}

float AimDownSights::fov_y_rad() const {
  const float hip = tuning_.hip_fov_y_deg * 3.14159265358979f / 180.0f;
  // Zoom by tan(fov / 2), as a lens would, with an ease-in-out blend.
  const float t = blend_ * blend_ * (3.0f - 2.0f * blend_);
  const float zoom = 1.0f + (tuning_.zoom - 1.0f) * t;
  return 2.0f * std::atan(std::tan(0.5f * hip) / zoom);
}

float AimDownSights::f_number() const {
  // Interpolated in stops (log2 of the f-number squared), like an aperture ring.
  const float t = blend_ * blend_ * (3.0f - 2.0f * blend_);
  return std::exp2(std::log2(tuning_.hip_f_number) * (1 - t) + std::log2(tuning_.aim_f_number) * t);
}

float AimDownSights::look_scale() const {
  return 1.0f + (tuning_.look_scale_aimed - 1.0f) * blend_;
}

float focal_length_mm(float fov_y_rad, float sensor_width_mm, float aspect) {
  return sensor_width_mm / aspect / 2.0f / std::tan(0.5f * fov_y_rad);
}

float fov_y_rad_of(float focal_length_mm, float sensor_width_mm, float aspect) {
  return 2.0f * std::atan(sensor_width_mm / aspect / (2.0f * focal_length_mm));
}

}  // namespace game
