#include "props.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "prng.h"

namespace scenes {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Points on a half round moulding: centre (cr, cy), radius r, from below round the outside
// to above, `steps` segments.
void add_torus_profile(std::vector<glm::vec2>& profile, float cr, float cy, float r, int steps) {
  for (int i = 0; i <= steps; ++i) {
    const float a = kPi * (static_cast<float>(i) / static_cast<float>(steps) - 0.5f);
    profile.emplace_back(cr + r * std::cos(a), cy + r * std::sin(a));
  }
}

}  // namespace

MeshData make_column(float height, float radius, int segments, float uv_per_metre) {
  const float r = radius;
  const float half = column_abacus_half_width(r);
  const float plinth_top = 0.45f * r;
  const float abacus_bottom = height - 0.3f * r;
  const float capital_bottom = abacus_bottom - 0.55f * r;

  std::vector<glm::vec2> profile;
  // Attic base: a large torus, a step, a small torus, a step in to the shaft.
  add_torus_profile(profile, 1.2f * r, plinth_top + 0.18f * r, 0.18f * r, 6);
  profile.emplace_back(1.06f * r, plinth_top + 0.36f * r);
  add_torus_profile(profile, 1.06f * r, plinth_top + 0.46f * r, 0.1f * r, 4);
  profile.emplace_back(r, plinth_top + 0.56f * r);
  // The shaft, narrowing by 12% towards the top (entasis), then the astragal ring.
  const float shaft_bottom = plinth_top + 0.56f * r, shaft_top = capital_bottom - 0.12f * r;
  for (int i = 1; i <= 10; ++i) {
    const float t = static_cast<float>(i) / 10.0f;
    profile.emplace_back(r * (1.0f - 0.12f * std::pow(t, 1.5f)),
                         shaft_bottom + t * (shaft_top - shaft_bottom));
  }
  add_torus_profile(profile, 0.88f * r, capital_bottom - 0.06f * r, 0.06f * r, 4);
  // Neck, then the echinus swelling out to meet the abacus.
  profile.emplace_back(0.88f * r, capital_bottom + 0.15f * r);
  for (int i = 1; i <= 6; ++i) {
    const float t = static_cast<float>(i) / 6.0f;
    profile.emplace_back(
        0.88f * r + 0.47f * r * (1.0f - (1.0f - t) * (1.0f - t)),
        capital_bottom + 0.15f * r + t * (abacus_bottom - capital_bottom - 0.15f * r));
  }
  MeshData column = make_lathe(profile, segments, 2.0f, uv_per_metre);
  column.append(
      make_box(glm::vec3(-half, 0.0f, -half), glm::vec3(half, plinth_top, half), uv_per_metre));
  column.append(make_box(glm::vec3(-half, abacus_bottom, -half), glm::vec3(half, height, half),
                         uv_per_metre));
  return column;
}

MeshData make_arch_bay(float width, float spring_y, float top_y, float radius, float thickness,
                       int arc_segments, float uv_per_metre) {
  const float hw = 0.5f * width, hz = 0.5f * thickness;
  // Angles from pi (left springing) down to 0 (right), plus the directions of the two top
  // corners so the outer outline keeps its corners when the arc is projected onto it.
  std::vector<float> angles;
  for (int i = 0; i <= arc_segments; ++i) {
    angles.push_back(kPi * (1.0f - static_cast<float>(i) / static_cast<float>(arc_segments)));
  }
  const float corner = std::atan2(top_y - spring_y, hw);
  angles.push_back(corner);
  angles.push_back(kPi - corner);
  std::sort(angles.begin(), angles.end(), std::greater<float>());

  struct Pair {
    glm::vec2 arc, outline;
  };
  std::vector<Pair> ring;
  for (float a : angles) {
    const glm::vec2 dir(std::cos(a), std::sin(a));
    // Where the ray from the arch centre leaves the rectangle [-hw, hw] x [spring_y, top_y].
    float t = std::numeric_limits<float>::max();
    if (std::abs(dir.x) > 1e-6f) t = std::min(t, hw / std::abs(dir.x));
    if (dir.y > 1e-6f) t = std::min(t, (top_y - spring_y) / dir.y);
    ring.push_back({glm::vec2(0.0f, spring_y) + radius * dir, glm::vec2(0.0f, spring_y) + t * dir});
  }

  MeshData mesh;
  auto face_uv = [&](const glm::vec2& p, float sign) {
    return glm::vec2(sign * p.x, -p.y) * uv_per_metre;
  };
  for (float side : {1.0f, -1.0f}) {
    const glm::vec3 normal(0.0f, 0.0f, side);
    const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
    for (const Pair& p : ring) {
      mesh.add_vertex(glm::vec3(p.arc, side * hz), normal, face_uv(p.arc, side));
      mesh.add_vertex(glm::vec3(p.outline, side * hz), normal, face_uv(p.outline, side));
    }
    for (std::uint32_t k = 0; k + 1 < ring.size(); ++k) {
      const std::uint32_t a0 = base + 2 * k, b0 = a0 + 1, a1 = a0 + 2, b1 = a0 + 3;
      // The ring runs clockwise seen from +Z, so the +Z face takes it backwards.
      if (side > 0.0f) {
        mesh.add_quad(a0, a1, b1, b0);
      } else {
        mesh.add_quad(a0, b0, b1, a1);
      }
    }
  }
  // The intrados, facing the arch centre.
  const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
  float arc_length = 0.0f;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    if (k > 0) arc_length += glm::length(ring[k].arc - ring[k - 1].arc);
    const glm::vec2 inward = glm::normalize(glm::vec2(0.0f, spring_y) - ring[k].arc);
    const glm::vec3 n(inward, 0.0f);
    mesh.add_vertex(glm::vec3(ring[k].arc, hz), n, glm::vec2(arc_length, 0.0f) * uv_per_metre);
    mesh.add_vertex(glm::vec3(ring[k].arc, -hz), n,
                    glm::vec2(arc_length, thickness) * uv_per_metre);
  }
  for (std::uint32_t k = 0; k + 1 < ring.size(); ++k) {
    const std::uint32_t front = base + 2 * k, back = front + 1;
    mesh.add_quad(front, back, back + 2, front + 2);
  }
  drop_degenerate_triangles(mesh);  // the corner directions may duplicate a sample
  return mesh;
}

MeshData make_baluster(float height, int segments) {
  const float h = height;
  const std::vector<glm::vec2> profile = {
      {0.09f * h, 0.0f},      {0.09f * h, 0.06f * h},  {0.06f * h, 0.09f * h},
      {0.09f * h, 0.2f * h},  {0.115f * h, 0.3f * h},  {0.11f * h, 0.4f * h},
      {0.085f * h, 0.5f * h}, {0.06f * h, 0.6f * h},   {0.045f * h, 0.7f * h},
      {0.05f * h, 0.78f * h}, {0.075f * h, 0.82f * h}, {0.075f * h, 0.86f * h},
      {0.06f * h, 0.88f * h}, {0.09f * h, 0.92f * h},  {0.09f * h, h},
  };
  return make_lathe(profile, segments, 1.0f, 2.0f, 40.0f);
}

MeshData make_banner(const glm::vec3& top_left, const glm::vec3& across, float length,
                     const glm::vec3& front, int cells_u, int cells_v, std::uint64_t seed) {
  SplitMix64 rng(seed);
  const float phase = rng.uniform(0.0f, 2.0f * kPi);
  const float ripple_waves = rng.uniform(1.5f, 3.0f);
  const glm::vec3 down(0.0f, -length, 0.0f);
  const float width = glm::length(across);
  const float billow = 0.04f * width, ripple = 0.018f * width;

  MeshData mesh;
  for (int j = 0; j <= cells_v; ++j) {
    for (int i = 0; i <= cells_u; ++i) {
      const float s = static_cast<float>(i) / static_cast<float>(cells_u);
      const float t = static_cast<float>(j) / static_cast<float>(cells_v);
      // Pinned along the top (no displacement at t = 0), swelling and rippling below.
      const float d =
          billow * std::sin(kPi * s) * std::pow(t, 0.7f) +
          ripple * std::sin(2.0f * kPi * (ripple_waves * s + 0.6f * t) + phase) * std::pow(t, 1.2f);
      mesh.add_vertex(top_left + s * across + t * down + d * front, front, glm::vec2(s, t));
    }
  }
  // s along `across` and t down: cross(across, down) is the grid's winding normal.
  const bool flip = glm::dot(glm::cross(across, down), front) < 0.0f;
  const auto row = static_cast<std::uint32_t>(cells_u + 1);
  for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(cells_v); ++j) {
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(cells_u); ++i) {
      const std::uint32_t a = j * row + i;
      if (flip) {
        mesh.add_quad(a, a + row, a + row + 1, a + 1);
      } else {
        mesh.add_quad(a, a + 1, a + row + 1, a + row);
      }
    }
  }
  recompute_normals(mesh);
  return mesh;
}

MeshData make_pot(float radius, float height, int segments) {
  const float r = radius, h = height;
  const std::vector<glm::vec2> profile = {
      {0.62f * r, 0.0f},    {0.66f * r, 0.05f * h}, {0.78f * r, 0.35f * h},
      {0.9f * r, 0.7f * h}, {0.95f * r, 0.88f * h}, {1.05f * r, 0.9f * h},
      {1.05f * r, h},       {0.93f * r, h},         {0.9f * r, 0.88f * h},
  };
  return make_lathe(profile, segments, 3.0f, 2.0f);
}

MeshData make_soil(float radius, float y, int segments) {
  return make_lathe({{radius, y}, {0.0f, y}}, segments, 1.0f, 1.0f);
}

MeshData make_leaves(int count, float leaf_length, float leaf_width, float base_y,
                     std::uint64_t seed) {
  SplitMix64 rng(seed);
  constexpr int kRows = 5;  // points along each leaf
  MeshData mesh;
  for (int i = 0; i < count; ++i) {
    // Golden-angle spacing round the stem with a little jitter, like a real rosette.
    const float yaw = 2.39996323f * static_cast<float>(i) + rng.uniform(-0.2f, 0.2f);
    const float rise = rng.uniform(0.55f, 1.25f);  // initial angle above horizontal
    const float droop = rng.uniform(0.6f, 1.3f);   // how far it bends over by the tip
    const float len = leaf_length * rng.uniform(0.7f, 1.1f);
    const glm::vec3 out(std::cos(yaw), 0.0f, std::sin(yaw));
    const glm::vec3 side(-std::sin(yaw), 0.0f, std::cos(yaw));
    glm::vec3 p(0.02f * out.x, base_y + rng.uniform(0.0f, 0.05f), 0.02f * out.z);
    const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
    for (int k = 0; k < kRows; ++k) {
      const float sigma = static_cast<float>(k) / static_cast<float>(kRows - 1);
      const float angle = rise - droop * sigma;
      const glm::vec3 tangent = std::cos(angle) * out + glm::vec3(0.0f, std::sin(angle), 0.0f);
      // The leaf's upper face: side x tangent points up for a leaf reaching outwards.
      const glm::vec3 normal = glm::normalize(glm::cross(side, tangent));
      const float v = 1.0f - sigma;  // stem at v = 1, tip at v = 0 in the leaf texture
      mesh.add_vertex(p - 0.5f * leaf_width * side, normal, glm::vec2(0.0f, v));
      mesh.add_vertex(p + 0.5f * leaf_width * side, normal, glm::vec2(1.0f, v));
      p += tangent * (len / static_cast<float>(kRows - 1));
    }
    for (std::uint32_t k = 0; k + 1 < kRows; ++k) {
      const std::uint32_t l0 = base + 2 * k, r0 = l0 + 1, l1 = l0 + 2, r1 = l0 + 3;
      mesh.add_quad(l0, r0, r1, l1);
    }
  }
  return mesh;
}

MeshData make_pedestal(float height, float radius, int segments) {
  const float r = radius, h = height;
  std::vector<glm::vec2> profile = {{1.3f * r, 0.0f}, {1.3f * r, 0.08f * h}, {1.15f * r, 0.1f * h}};
  add_torus_profile(profile, 1.1f * r, 0.13f * h, 0.03f * h, 4);
  profile.emplace_back(r, 0.16f * h);
  profile.emplace_back(r, 0.84f * h);
  add_torus_profile(profile, 1.1f * r, 0.87f * h, 0.03f * h, 4);
  profile.emplace_back(1.3f * r, 0.92f * h);
  profile.emplace_back(1.3f * r, h);
  profile.emplace_back(0.0f, h);
  return make_lathe(profile, segments, 2.0f, 2.0f);
}

}  // namespace scenes
