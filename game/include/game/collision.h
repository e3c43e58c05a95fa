// Enough collision to walk the atrium: the scene's triangles in a uniform grid, and spheres
// pushed out of them. The player is a stack of spheres (a capsule, roughly).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/scene.h"

namespace game {

struct Triangle {
  glm::vec3 a, b, c;
};

// The closest point of triangle t to p.
glm::vec3 closest_point_on_triangle(const glm::vec3& p, const Triangle& t);

class CollisionWorld {
 public:
  CollisionWorld() = default;
  // Every triangle of the scene except alpha-masked ones (leaves, chain-link): those are
  // see-through and would make the player snag on foliage.
  explicit CollisionWorld(const engine::Scene& scene);
  explicit CollisionWorld(std::vector<Triangle> triangles);

  struct Contact {
    bool hit = false;
    glm::vec3 push{0.0f};    // move the sphere by this to leave every triangle
    glm::vec3 normal{0.0f};  // of the deepest contact (unit)
    bool ground = false;     // some contact faces up (slope under ~45 degrees)
  };
  // Pushes a sphere out of the triangles it overlaps (a few relaxation rounds).
  Contact resolve_sphere(glm::vec3& center, float radius) const;
  // How far a sphere falls from center before it touches something, up to max_drop (then
  // max_drop): whether a spawn point has ground under it.
  float drop_distance(const glm::vec3& center, float radius, float max_drop) const;

 private:
  void build();
  template <class F>
  void for_each_near(const glm::vec3& lo, const glm::vec3& hi, F&& f) const;

  std::vector<Triangle> triangles_;
  glm::vec3 origin_{0.0f};
  float cell_ = 1.0f;
  glm::ivec3 dims_{0};
  std::vector<std::uint32_t> cell_start_;  // CSR: cell -> triangle ids
  std::vector<std::uint32_t> cell_items_;
  mutable std::vector<std::uint32_t> seen_;  // per triangle: query stamp, to test each once
  mutable std::uint32_t stamp_ = 0;
};

}  // namespace game
