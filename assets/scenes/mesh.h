// Triangle meshes for the scene generator: an indexed triangle list with normals and UVs, and
// the few shapes the scenes are built from (boxes, subdivided quads, surfaces of revolution).
// Every builder emits counter-clockwise front faces and outward unit normals; the verifier
// checks that each triangle's winding agrees with its vertex normals.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace scenes {

struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // unit length, one per position
  std::vector<glm::vec2> uvs;      // one per position (zeros where a mesh is untextured)
  std::vector<std::uint32_t> indices;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return indices.size() / 3; }

  std::uint32_t add_vertex(const glm::vec3& position, const glm::vec3& normal,
                           const glm::vec2& uv = glm::vec2(0.0f));
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);
  // Two triangles for a quad whose corners a, b, c, d run counter-clockwise seen from the front.
  void add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d);

  void append(const MeshData& other);
  void append(const MeshData& other, const glm::mat4& transform);
  // Positions by the matrix, normals by its inverse transpose; a mirroring matrix also flips
  // the winding so front faces stay counter-clockwise.
  void transform(const glm::mat4& matrix);
  // UVs scaled (texture repeats per metre are chosen by the caller).
  void scale_uvs(const glm::vec2& scale);
};

// An axis-aligned box between two opposite corners (in any order). UVs are the face's world
// coordinates times uv_per_metre, so a tiling texture keeps its scale whatever the box's size.
MeshData make_box(const glm::vec3& corner_a, const glm::vec3& corner_b, float uv_per_metre = 1.0f);

// A flat parallelogram origin + s * edge_u + t * edge_v, s, t in [0, 1], split into
// cells_u x cells_v quads. Front face (and normal) along cross(edge_u, edge_v). UV (s, t)
// times uv_repeat.
MeshData make_grid(const glm::vec3& origin, const glm::vec3& edge_u, const glm::vec3& edge_v,
                   int cells_u, int cells_v, const glm::vec2& uv_repeat = glm::vec2(1.0f));

// A surface of revolution about +Y. profile: (radius, height) points from the bottom upwards
// (a profile point on the axis closes the surface there). Corners sharper than crease_degrees
// get split normals; smooth bends share them. U runs once around (times u_repeat), V is the
// profile's arc length times v_per_metre.
MeshData make_lathe(const std::vector<glm::vec2>& profile, int segments, float u_repeat = 1.0f,
                    float v_per_metre = 1.0f, float crease_degrees = 35.0f);

MeshData make_sphere(float radius, int rings, int segments);

// A closed cylinder from y0 to y1 about the Y axis.
MeshData make_cylinder(float radius, float y0, float y1, int segments, float u_repeat = 1.0f,
                       float v_per_metre = 1.0f);

// A cylinder from a to b (a thin rod: rails, wires, posts), closed at both ends.
MeshData make_rod(const glm::vec3& a, const glm::vec3& b, float radius, int segments);

// Turns a closed mesh inside out (normals negated, winding reversed): a room or a sky box
// seen from within.
void flip_inside_out(MeshData& mesh);

// Area-weighted vertex normals from the triangles (for displaced grids such as cloth).
void recompute_normals(MeshData& mesh);

// A triangle too thin to have a meaningful orientation: an edge shorter than 1e-5 of the
// longest (a collapsed pole, where positions differ only by rounding), or its corners
// collinear. The verifier applies the same test.
bool is_degenerate(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Removes degenerate triangles, e.g. at the poles of a parametric surface, and then the
// vertices that no triangle uses.
void drop_degenerate_triangles(MeshData& mesh);

struct Bounds {
  glm::vec3 lo{0.0f};
  glm::vec3 hi{0.0f};
};
Bounds bounds_of(const MeshData& mesh);

// A rotation about +Y by the angle in radians, then a translation: the usual way to place
// furniture on a floor.
glm::mat4 place(const glm::vec3& position, float yaw = 0.0f, float scale = 1.0f);

}  // namespace scenes
