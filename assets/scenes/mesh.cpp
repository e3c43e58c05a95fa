#include "mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

namespace scenes {

namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

glm::vec3 safe_normalize(const glm::vec3& v, const glm::vec3& fallback) {
  const float len = glm::length(v);
  return len > 1e-20f ? v / len : fallback;
}

}  // namespace

std::uint32_t MeshData::add_vertex(const glm::vec3& position, const glm::vec3& normal,
                                   const glm::vec2& uv) {
  positions.push_back(position);
  normals.push_back(normal);
  uvs.push_back(uv);
  return static_cast<std::uint32_t>(positions.size() - 1);
}

void MeshData::add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  indices.insert(indices.end(), {a, b, c});
}

void MeshData::add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  add_triangle(a, b, c);
  add_triangle(a, c, d);
}

void MeshData::append(const MeshData& other) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  indices.reserve(indices.size() + other.indices.size());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

void MeshData::append(const MeshData& other, const glm::mat4& transform) {
  MeshData copy = other;
  copy.transform(transform);
  append(copy);
}

void MeshData::transform(const glm::mat4& matrix) {
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(matrix)));
  for (glm::vec3& p : positions) p = glm::vec3(matrix * glm::vec4(p, 1.0f));
  for (glm::vec3& n : normals) n = safe_normalize(normal_matrix * n, n);
  if (glm::determinant(glm::mat3(matrix)) < 0.0f) {
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
      std::swap(indices[t + 1], indices[t + 2]);
  }
}

void MeshData::scale_uvs(const glm::vec2& scale) {
  for (glm::vec2& uv : uvs) uv *= scale;
}

MeshData make_box(const glm::vec3& corner_a, const glm::vec3& corner_b, float uv_per_metre) {
  const glm::vec3 lo = glm::min(corner_a, corner_b), hi = glm::max(corner_a, corner_b);
  struct Face {
    glm::vec3 normal, u, v;  // cross(u, v) == normal
  };
  static constexpr Face kFaces[6] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  const glm::vec3 centre = 0.5f * (lo + hi);
  const glm::vec3 half = 0.5f * (hi - lo);
  MeshData mesh;
  for (const Face& f : kFaces) {
    const glm::vec3 c = centre + f.normal * glm::abs(glm::dot(half, f.normal));
    const glm::vec3 hu = f.u * glm::abs(glm::dot(half, f.u));
    const glm::vec3 hv = f.v * glm::abs(glm::dot(half, f.v));
    const glm::vec3 corners[4] = {c - hu - hv, c + hu - hv, c + hu + hv, c - hu + hv};
    std::uint32_t idx[4];
    for (int k = 0; k < 4; ++k) {
      // Image rows run downwards, so world "up" along v maps to decreasing texture v.
      const glm::vec2 uv(glm::dot(corners[k], f.u), -glm::dot(corners[k], f.v));
      idx[k] = mesh.add_vertex(corners[k], f.normal, uv * uv_per_metre);
    }
    mesh.add_quad(idx[0], idx[1], idx[2], idx[3]);
  }
  return mesh;
}

MeshData make_grid(const glm::vec3& origin, const glm::vec3& edge_u, const glm::vec3& edge_v,
                   int cells_u, int cells_v, const glm::vec2& uv_repeat) {
  MeshData mesh;
  const glm::vec3 normal = glm::normalize(glm::cross(edge_u, edge_v));
  for (int j = 0; j <= cells_v; ++j) {
    for (int i = 0; i <= cells_u; ++i) {
      const float s = static_cast<float>(i) / static_cast<float>(cells_u);
      const float t = static_cast<float>(j) / static_cast<float>(cells_v);
      mesh.add_vertex(origin + s * edge_u + t * edge_v, normal, glm::vec2(s, t) * uv_repeat);
    }
  }
  const auto row = static_cast<std::uint32_t>(cells_u + 1);
  for (int j = 0; j < cells_v; ++j) {
    for (int i = 0; i < cells_u; ++i) {
      const auto a = static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      mesh.add_quad(a, a + 1, a + 1 + row, a + row);
    }
  }
  return mesh;
}

MeshData make_lathe(const std::vector<glm::vec2>& profile, int segments, float u_repeat,
                    float v_per_metre, float crease_degrees) {
  // A ring is one profile point with one normal; a sharp corner yields two rings at the same
  // point, and quads join only consecutive rings that belong to the same profile edge.
  struct Ring {
    glm::vec2 point;
    glm::vec2 normal;  // (radial, vertical)
    float v;
    int edge;  // the profile edge this ring starts (or -1 at the end)
  };
  const std::size_t n = profile.size();
  std::vector<glm::vec2> edge_normals(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const glm::vec2 t = profile[i + 1] - profile[i];
    // Going up the profile, outward is to the right: (dy, -dr).
    edge_normals[i] = glm::normalize(glm::vec2(t.y, -t.x));
  }
  const float cos_crease = std::cos(crease_degrees * std::numbers::pi_v<float> / 180.0f);
  std::vector<Ring> rings;
  float arc = 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) arc += glm::length(profile[i] - profile[i - 1]);
    const float v = arc * v_per_metre;
    const bool has_in = i > 0, has_out = i + 1 < n;
    if (has_in && has_out && glm::dot(edge_normals[i - 1], edge_normals[i]) >= cos_crease) {
      rings.push_back({profile[i], glm::normalize(edge_normals[i - 1] + edge_normals[i]), v,
                       static_cast<int>(i)});
      continue;
    }
    if (profile[i].x == 0.0f) {
      // A smooth surface meets the axis at right angles: its normal there is vertical.
      const float up = (has_in ? edge_normals[i - 1].y : edge_normals[i].y) >= 0.0f ? 1.0f : -1.0f;
      rings.push_back({profile[i], glm::vec2(0.0f, up), v, has_out ? static_cast<int>(i) : -1});
      continue;
    }
    if (has_in) rings.push_back({profile[i], edge_normals[i - 1], v, -1});
    if (has_out) rings.push_back({profile[i], edge_normals[i], v, static_cast<int>(i)});
  }

  MeshData mesh;
  const auto columns = static_cast<std::uint32_t>(segments + 1);  // seam duplicated for UVs
  for (const Ring& ring : rings) {
    for (int s = 0; s <= segments; ++s) {
      const float u = static_cast<float>(s) / static_cast<float>(segments);
      const float angle = kTwoPi * u;
      // Angle increases from +Z towards +X, which with V going up faces outward.
      const glm::vec3 radial(std::sin(angle), 0.0f, std::cos(angle));
      const glm::vec3 p = radial * ring.point.x + glm::vec3(0.0f, ring.point.y, 0.0f);
      const glm::vec3 normal = radial * ring.normal.x + glm::vec3(0.0f, ring.normal.y, 0.0f);
      mesh.add_vertex(p, glm::normalize(normal), glm::vec2(u * u_repeat, ring.v));
    }
  }
  for (std::size_t r = 0; r + 1 < rings.size(); ++r) {
    if (rings[r].edge < 0 ||
        rings[r + 1].point != profile[static_cast<std::size_t>(rings[r].edge) + 1]) {
      continue;  // the two rings are the two sides of one crease, not an edge
    }
    const auto base = static_cast<std::uint32_t>(r) * columns;
    for (std::uint32_t s = 0; s < static_cast<std::uint32_t>(segments); ++s) {
      const std::uint32_t a = base + s, b = base + s + 1;
      const std::uint32_t c = b + columns, d = a + columns;
      // Triangles that touch the axis collapse; drop those rather than emit zero-area ones.
      if (rings[r].point.x > 0.0f) mesh.add_triangle(a, b, c);
      if (rings[r + 1].point.x > 0.0f) mesh.add_triangle(a, c, d);
    }
  }
  drop_degenerate_triangles(mesh);
  return mesh;
}

MeshData make_sphere(float radius, int rings, int segments) {
  std::vector<glm::vec2> profile;
  for (int i = 0; i <= rings; ++i) {
    const float a = std::numbers::pi_v<float> * (static_cast<float>(i) / rings - 0.5f);
    profile.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  profile.front().x = 0.0f;
  profile.back().x = 0.0f;
  return make_lathe(profile, segments, 1.0f, 1.0f / (std::numbers::pi_v<float> * radius), 89.0f);
}

MeshData make_cylinder(float radius, float y0, float y1, int segments, float u_repeat,
                       float v_per_metre) {
  return make_lathe({{0.0f, y0}, {radius, y0}, {radius, y1}, {0.0f, y1}}, segments, u_repeat,
                    v_per_metre);
}

MeshData make_rod(const glm::vec3& a, const glm::vec3& b, float radius, int segments) {
  const glm::vec3 axis = b - a;
  const float length = glm::length(axis);
  const glm::vec3 y = axis / length;
  const glm::vec3 helper = std::abs(y.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 x = glm::normalize(glm::cross(y, helper));
  const glm::vec3 z = glm::cross(x, y);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(x, 0.0f);
  m[1] = glm::vec4(y, 0.0f);
  m[2] = glm::vec4(z, 0.0f);
  m[3] = glm::vec4(a, 1.0f);
  MeshData rod = make_cylinder(radius, 0.0f, length, segments);
  rod.transform(m);
  return rod;
}

void flip_inside_out(MeshData& mesh) {
  for (glm::vec3& n : mesh.normals) n = -n;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

void recompute_normals(MeshData& mesh) {
  std::vector<glm::vec3> sum(mesh.positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    // The cross product's length is twice the area: area weighting for free.
    const glm::vec3 n =
        glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    sum[a] += n;
    sum[b] += n;
    sum[c] += n;
  }
  for (std::size_t i = 0; i < sum.size(); ++i) {
    mesh.normals[i] = safe_normalize(sum[i], mesh.normals[i]);
  }
}

bool is_degenerate(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const float ab = glm::length(b - a), bc = glm::length(c - b), ca = glm::length(a - c);
  const float longest = std::max({ab, bc, ca});
  const float shortest = std::min({ab, bc, ca});
  const float twice_area = glm::length(glm::cross(b - a, c - a));
  return !(shortest > 1e-5f * longest) || !(twice_area > 1e-9f * longest * longest);
}

void drop_degenerate_triangles(MeshData& mesh) {
  std::vector<std::uint32_t> kept;
  kept.reserve(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    if (is_degenerate(mesh.positions[a], mesh.positions[b], mesh.positions[c])) continue;
    kept.insert(kept.end(), {a, b, c});
  }
  // Compact the vertices in first-use order, so the result does not depend on the old layout.
  constexpr std::uint32_t kUnused = 0xFFFFFFFFu;
  std::vector<std::uint32_t> remap(mesh.positions.size(), kUnused);
  MeshData out;
  out.indices.reserve(kept.size());
  for (std::uint32_t i : kept) {
    if (remap[i] == kUnused) {
      remap[i] = out.add_vertex(mesh.positions[i], mesh.normals[i], mesh.uvs[i]);
    }
    out.indices.push_back(remap[i]);
  }
  mesh = std::move(out);
}

Bounds bounds_of(const MeshData& mesh) {
  Bounds b;
  if (mesh.positions.empty()) return b;
  b.lo = b.hi = mesh.positions.front();
  for (const glm::vec3& p : mesh.positions) {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
  return b;
}

glm::mat4 place(const glm::vec3& position, float yaw, float scale) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), position);
  m = glm::rotate(m, yaw, glm::vec3(0.0f, 1.0f, 0.0f));
  return glm::scale(m, glm::vec3(scale));
}

}  // namespace scenes
