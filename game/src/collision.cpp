#include "game/collision.h"

#include <algorithm>
#include <cmath>

namespace game {

// Closest point on a triangle by its Voronoi regions (vertex, edge, face), after the
// standard derivation with barycentric coordinates.
glm::vec3 closest_point_on_triangle(const glm::vec3& p, const Triangle& t) {
  const glm::vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return t.a;
  const glm::vec3 bp = p - t.b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return t.b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return t.a + ab * (d1 / (d1 - d3));
  const glm::vec3 cp = p - t.c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return t.c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return t.a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return t.a + ab * (vb * denom) + ac * (vc * denom);
}

CollisionWorld::CollisionWorld(const engine::Scene& scene) {
  for (const engine::Mesh& m : scene.meshes) {
    if (m.material >= 0 &&
        scene.materials[static_cast<std::size_t>(m.material)].alpha_mode == engine::AlphaMode::Mask)
      continue;
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3)
      triangles_.push_back({m.positions[m.indices[i]], m.positions[m.indices[i + 1]],
                            m.positions[m.indices[i + 2]]});
  }
  build();
}

CollisionWorld::CollisionWorld(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
  build();
}

void CollisionWorld::build() {
  if (triangles_.empty()) return;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const Triangle& t : triangles_) {
    lo = glm::min(lo, glm::min(t.a, glm::min(t.b, t.c)));
    hi = glm::max(hi, glm::max(t.a, glm::max(t.b, t.c)));
  }
  // About 1 m cells (a body is 0.6 m wide), coarser for huge scenes so the grid stays small.
  const glm::vec3 extent = hi - lo;
  cell_ = std::max(1.0f, std::max(extent.x, std::max(extent.y, extent.z)) / 160.0f);
  origin_ = lo;
  dims_ = glm::max(glm::ivec3(1), glm::ivec3(glm::floor(extent / cell_)) + 1);
  const std::size_t cells = static_cast<std::size_t>(dims_.x) * dims_.y * dims_.z;
  auto cell_range = [&](const Triangle& t, glm::ivec3& c0, glm::ivec3& c1) {
    const glm::vec3 tlo = glm::min(t.a, glm::min(t.b, t.c)),
                    thi = glm::max(t.a, glm::max(t.b, t.c));
    c0 = glm::clamp(glm::ivec3(glm::floor((tlo - origin_) / cell_)), glm::ivec3(0), dims_ - 1);
    c1 = glm::clamp(glm::ivec3(glm::floor((thi - origin_) / cell_)), glm::ivec3(0), dims_ - 1);
  };
  auto cell_index = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * dims_.y + y) * dims_.x + x;
  };
  std::vector<std::uint32_t> counts(cells + 1, 0);
  for (const Triangle& t : triangles_) {
    glm::ivec3 c0, c1;
    cell_range(t, c0, c1);
    for (int z = c0.z; z <= c1.z; ++z)
      for (int y = c0.y; y <= c1.y; ++y)
        for (int x = c0.x; x <= c1.x; ++x) ++counts[cell_index(x, y, z) + 1];
  }
  for (std::size_t i = 1; i <= cells; ++i) counts[i] += counts[i - 1];
  cell_start_ = counts;
  cell_items_.resize(counts[cells]);
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (std::uint32_t id = 0; id < triangles_.size(); ++id) {
    glm::ivec3 c0, c1;
    cell_range(triangles_[id], c0, c1);
    for (int z = c0.z; z <= c1.z; ++z)
      for (int y = c0.y; y <= c1.y; ++y)
        for (int x = c0.x; x <= c1.x; ++x) cell_items_[fill[cell_index(x, y, z)]++] = id;
  }
  seen_.assign(triangles_.size(), 0);
}

template <class F>
void CollisionWorld::for_each_near(const glm::vec3& lo, const glm::vec3& hi, F&& f) const {
  if (triangles_.empty()) return;
  if (++stamp_ == 0) {  // wrapped: forget every old stamp
    std::fill(seen_.begin(), seen_.end(), 0);
    stamp_ = 1;
  }
  const glm::ivec3 c0 = glm::ivec3(glm::floor((lo - origin_) / cell_));
  const glm::ivec3 c1 = glm::ivec3(glm::floor((hi - origin_) / cell_));
  if (glm::any(glm::lessThan(c1, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(c0, dims_)))
    return;
  const glm::ivec3 a = glm::clamp(c0, glm::ivec3(0), dims_ - 1);
  const glm::ivec3 b = glm::clamp(c1, glm::ivec3(0), dims_ - 1);
  for (int z = a.z; z <= b.z; ++z)
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * dims_.y + y) * dims_.x + x;
        for (std::uint32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
          const std::uint32_t id = cell_items_[i];
          if (seen_[id] == stamp_) continue;
          seen_[id] = stamp_;
          f(triangles_[id]);
        }
      }
}

CollisionWorld::Contact CollisionWorld::resolve_sphere(glm::vec3& center, float radius) const {
  Contact contact;
  const glm::vec3 start = center;
  float deepest = 0;
  // Relaxation: push out of the deepest overlap, then look again; corners need a few rounds.
  for (int round = 0; round < 4; ++round) {
    bool moved = false;
    glm::vec3 best_push(0.0f), best_normal(0.0f);
    float best_depth = 0;
    for_each_near(center - radius, center + radius, [&](const Triangle& t) {
      const glm::vec3 q = closest_point_on_triangle(center, t);
      const glm::vec3 d = center - q;
      const float dist2 = glm::dot(d, d);
      if (dist2 >= radius * radius) return;
      const float dist = std::sqrt(dist2);
      glm::vec3 n;
      if (dist > 1e-6f) {
        n = d / dist;
      } else {  // centre on the triangle: push along the face normal, towards where it came
        n = glm::normalize(glm::cross(t.b - t.a, t.c - t.a));
        if (glm::dot(n, start - q) < 0) n = -n;
      }
      const float depth = radius - dist;
      if (n.y > 0.7f) contact.ground = true;
      if (depth > best_depth) {
        best_depth = depth;
        best_push = n * depth;
        best_normal = n;
      }
    });
    if (best_depth > 0) {
      center += best_push;
      moved = true;
      if (best_depth > deepest) {
        deepest = best_depth;
        contact.normal = best_normal;
      }
    }
    if (!moved) break;
  }
  contact.push = center - start;
  contact.hit = deepest > 0;
  return contact;
}

float CollisionWorld::drop_distance(const glm::vec3& center, float radius, float max_drop) const {
  const float step = 0.5f * radius;
  for (float d = 0; d < max_drop; d += step) {
    glm::vec3 c = center - glm::vec3(0, d, 0);
    if (resolve_sphere(c, radius).hit) return d;
  }
  return max_drop;
}

}  // namespace game
