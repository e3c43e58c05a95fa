// First-person movement: walk (gravity, jump, ground contact) or fly, sprint, mouse look,
// kept out of walls by CollisionWorld.
#pragma once

#include <glm/glm.hpp>

#include "game/collision.h"
#include "game/input.h"

namespace game {

struct MoveTuning {
  float walk_speed = 4.0f, sprint_speed = 8.0f;  // m/s
  float fly_speed = 6.0f, fly_sprint_speed = 16.0f;
  float gravity = 9.81f;     // m/s^2
  float jump_speed = 4.2f;   // m/s
  float eye_height = 1.65f;  // above the feet
  float radius = 0.3f;       // of the body's spheres
  float accel = 40.0f;       // m/s^2 towards the wanted velocity (snappy but not instant)
};

class Player {
 public:
  Player() = default;
  Player(const glm::vec3& eye, const glm::vec3& forward);

  // One fixed step. look_scale multiplies mouse look (smaller while aiming).
  void step(const Actions& actions, float dt, const CollisionWorld& world, float look_scale = 1);
  // Puts the eye at a place and a view direction (scripts, spawning); velocity stops.
  void set_pose(const glm::vec3& eye, float yaw_deg, float pitch_deg);

  glm::vec3 eye() const { return feet_ + glm::vec3(0, tuning_.eye_height, 0); }
  glm::vec3 forward() const;
  glm::vec3 up() const;
  float yaw_deg() const { return yaw_deg_; }
  float pitch_deg() const { return pitch_deg_; }
  bool flying() const { return flying_; }
  void set_flying(bool f) { flying_ = f; }
  bool grounded() const { return grounded_; }
  glm::vec3 velocity() const { return velocity_; }
  MoveTuning& tuning() { return tuning_; }

 private:
  void move_and_collide(const glm::vec3& displacement, const CollisionWorld& world);

  MoveTuning tuning_;
  glm::vec3 feet_{0.0f};
  glm::vec3 velocity_{0.0f};
  float yaw_deg_ = 0, pitch_deg_ = 0;  // yaw 0 looks down -Z, 90 down +X
  bool flying_ = false;
  bool grounded_ = false;
};

// yaw/pitch of a direction, in the Player's convention.
glm::vec2 yaw_pitch_of(const glm::vec3& direction);
glm::vec3 direction_of(float yaw_deg, float pitch_deg);

}  // namespace game
