#include "game/player.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace game {
namespace {

constexpr float kDeg = 3.14159265358979f / 180.0f;

}  // namespace

glm::vec3 direction_of(float yaw_deg, float pitch_deg) {
  const float y = yaw_deg * kDeg, p = pitch_deg * kDeg;
  return {std::sin(y) * std::cos(p), std::sin(p), -std::cos(y) * std::cos(p)};
}

glm::vec2 yaw_pitch_of(const glm::vec3& d) {
  const glm::vec3 n = glm::normalize(d);
  return {std::atan2(n.x, -n.z) / kDeg, std::asin(std::clamp(n.y, -1.0f, 1.0f)) / kDeg};
}

Player::Player(const glm::vec3& eye, const glm::vec3& forward) {
  const glm::vec2 yp = yaw_pitch_of(forward);
  set_pose(eye, yp.x, yp.y);
}

void Player::set_pose(const glm::vec3& eye, float yaw_deg, float pitch_deg) {
  feet_ = eye - glm::vec3(0, tuning_.eye_height, 0);
  yaw_deg_ = std::remainder(yaw_deg, 360.0f);
  pitch_deg_ = std::clamp(pitch_deg, -89.0f, 89.0f);
  velocity_ = glm::vec3(0.0f);
}

glm::vec3 Player::forward() const {
  return direction_of(yaw_deg_, pitch_deg_);
}

glm::vec3 Player::up() const {
  const glm::vec3 f = forward();
  const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
  return glm::cross(right, f);
}

void Player::step(const Actions& a, float dt, const CollisionWorld& world, float look_scale) {
  if (a.toggle_fly) flying_ = !flying_;
  // A huge look only wraps; one that is not finite (mouse deltas summed past the float range)
  // turns nothing, or the view and then the position would become NaN for good.
  const float yaw = a.look_deg.x * look_scale, pitch = a.look_deg.y * look_scale;
  if (std::isfinite(yaw)) yaw_deg_ = std::remainder(yaw_deg_ + yaw, 360.0f);
  if (std::isfinite(pitch)) pitch_deg_ = std::clamp(pitch_deg_ + pitch, -89.0f, 89.0f);

  const glm::vec3 flat_forward = direction_of(yaw_deg_, 0.0f);
  const glm::vec3 flat_right(-flat_forward.z, 0.0f, flat_forward.x);
  glm::vec3 wanted(0.0f);
  if (flying_) {
    const float speed = a.sprint ? tuning_.fly_sprint_speed : tuning_.fly_speed;
    wanted = (forward() * a.move.y + flat_right * a.move.x + glm::vec3(0, a.vertical, 0)) * speed;
    const float len = glm::length(wanted);
    if (len > speed) wanted *= speed / len;
  } else {
    const float speed = a.sprint ? tuning_.sprint_speed : tuning_.walk_speed;
    wanted = (flat_forward * a.move.y + flat_right * a.move.x) * speed;
  }
  // Accelerate towards the wanted velocity (horizontal only when walking; gravity owns y).
  auto approach = [&](float v, float target) {
    const float dv = target - v, max_dv = tuning_.accel * dt;
    return v + std::clamp(dv, -max_dv, max_dv);
  };
  velocity_.x = approach(velocity_.x, wanted.x);
  velocity_.z = approach(velocity_.z, wanted.z);
  if (flying_) {
    velocity_.y = approach(velocity_.y, wanted.y);
  } else {
    if (grounded_ && a.jump) velocity_.y = tuning_.jump_speed;
    velocity_.y -= tuning_.gravity * dt;
  }
  move_and_collide(velocity_ * dt, world);
}

void Player::move_and_collide(const glm::vec3& displacement, const CollisionWorld& world) {
  // Steps no longer than half a radius, so a fast player cannot pass through a thin wall.
  const float length = glm::length(displacement);
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / (0.5f * tuning_.radius))));
  const float r = tuning_.radius;
  // The body: feet, waist and head spheres, the top one just above the eye.
  const std::array<float, 3> heights = {r, 0.5f * (r + tuning_.eye_height), tuning_.eye_height};
  grounded_ = false;
  for (int i = 0; i < pieces; ++i) {
    feet_ += displacement / static_cast<float>(pieces);
    for (std::size_t k = 0; k < heights.size(); ++k) {
      glm::vec3 center = feet_ + glm::vec3(0, heights[k], 0);
      const CollisionWorld::Contact c = world.resolve_sphere(center, r);
      if (!c.hit) continue;
      feet_ += c.push;
      if (k == 0 && c.ground) grounded_ = true;
      // Lose the velocity into the surface (slide along walls, stop on floors and ceilings).
      const glm::vec3 n = glm::length(c.push) > 1e-7f ? glm::normalize(c.push) : c.normal;
      const float into = glm::dot(velocity_, n);
      if (into < 0) velocity_ -= n * into;
    }
  }
  if (grounded_ && velocity_.y < 0) velocity_.y = 0;
}

}  // namespace game
