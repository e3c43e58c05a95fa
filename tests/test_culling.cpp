// Culling whole meshes and clusters of triangles by their bounding boxes (renderer.cpp) before
// any triangle is set up must change no pixel. The reference is the same triangles as one
// mesh, reordered so that every cluster of consecutive triangles spans the whole scene: its box
// then reaches into the view and nothing is culled by box. No two triangles meet at the same
// depth (grids on planes that do not cross), so their order cannot change a pixel, and the
// two frames must agree to the bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <tuple>
#include <vector>

#include "engine/renderer.h"

namespace {

using engine::Camera;
using engine::Frame;
using engine::Mesh;
using engine::Renderer;
using engine::Scene;

// A grid of nx x nz quads (two triangles each) from corner along the axes u and v, normals
// tilted per vertex and uvs per vertex so every triangle's planes differ.
Mesh grid(const glm::vec3& corner, const glm::vec3& u, const glm::vec3& v, int nx, int nz,
          int material) {
  Mesh m;
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i <= nx; ++i) {
      const float s = static_cast<float>(i) / nx, t = static_cast<float>(j) / nz;
      m.positions.push_back(corner + s * u + t * v);
      m.normals.push_back(glm::normalize(n + 0.3f * std::sin(7.0f * s) * glm::normalize(u) +
                                         0.2f * std::cos(5.0f * t) * glm::normalize(v)));
      m.uvs.emplace_back(3.0f * s, 2.0f * t);
    }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i)
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                         at(i + 1, j + 1), at(i, j + 1)});
  m.material = material;
  return m;
}

// All the meshes as one, triangle k moved to (k * stride) mod count: consecutive triangles
// land far apart.
Mesh scattered(const std::vector<Mesh>& meshes) {
  Mesh m;
  for (const Mesh& part : meshes) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), part.positions.begin(), part.positions.end());
    m.normals.insert(m.normals.end(), part.normals.begin(), part.normals.end());
    m.uvs.insert(m.uvs.end(), part.uvs.begin(), part.uvs.end());
    for (const std::uint32_t i : part.indices) m.indices.push_back(base + i);
  }
  m.material = meshes.front().material;
  Mesh out = m;
  const std::size_t count = m.indices.size() / 3;
  std::size_t stride = count / 2 + 1;
  while (std::gcd(stride, count) != 1) ++stride;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t to = (k * stride) % count;
    for (int c = 0; c < 3; ++c) out.indices[3 * to + c] = m.indices[3 * k + c];
  }
  return out;
}

// A floor much larger than the view (so the frustum's sides and near plane cut it), five walls
// of a room above it (the camera may stand inside their boxes), one mesh wholly behind most
// cameras' backs, lit by a point light. offset moves everything (and the cameras), to test
// the culling far from the origin, where float rounding is coarser.
Scene culling_scene(bool scatter, const glm::vec3& offset) {
  Scene scene;
  engine::Material two_sided;
  two_sided.base_color = {0.8f, 0.7f, 0.6f, 1.0f};
  two_sided.double_sided = true;
  scene.materials.push_back(two_sided);
  std::vector<Mesh> meshes;
  // 120 x 140 quads: 33,600 triangles, several chunks and a partial last cluster.
  meshes.push_back(grid(offset + glm::vec3(-30, -1.5f, 10), {60, 0, 0}, {0, 0, -70}, 120, 140, 0));
  const glm::vec3 room = offset + glm::vec3(0.5f, 1.6f, -1.0f);  // its floor 0.1 m above
  const float h = 3.0f;
  const glm::vec3 ex(2 * h, 0, 0), ey(0, 2 * h, 0), ez(0, 0, 2 * h);
  const glm::vec3 lo = room - glm::vec3(h);
  for (const auto& [c, u, v] :
       {std::tuple{lo, ex, ey}, std::tuple{lo + ez, ex, ey}, std::tuple{lo, ey, ez},
        std::tuple{lo + ex, ey, ez}, std::tuple{lo + ey, ex, ez}})
    meshes.push_back(grid(c, u, v, 17, 15, 0));
  meshes.push_back(grid(offset + glm::vec3(-5, -1, 30), {10, 0, 0}, {0, 4, 0}, 20, 8, 0));
  if (scatter)
    scene.meshes.push_back(scattered(meshes));
  else
    scene.meshes = meshes;
  engine::Light point;
  point.position = offset + glm::vec3(1, 1.5f, -2);
  point.intensity = 30.0f;
  point.range = 40.0f;
  scene.lights.push_back(point);
  return scene;
}

struct View {
  glm::vec3 position, target;
  float zfar = std::numeric_limits<float>::infinity();
};

TEST(Culling, ClusterAndMeshBoxesChangeNoPixel) {
  // Looking along the floor, turned so the frustum's sides cut it at an angle; from inside
  // the room's box; from outside it, looking past its corner; looking down at the floor's
  // edge; straight up (the floor wholly below the view); 0.4 m before a wall (all of it
  // near the near plane); low over the floor, looking across its rows
  // (culled and drawn clusters alternate along the triangle order); with a far plane 12 m out.
  const View views[] = {
      {{0, 0, 0}, {0.6f, -0.2f, -1}},       {{0.5f, 1.6f, -3.6f}, {0.5f, 1.6f, -5}},
      {{-29, -1.2f, -25}, {0, -1.5f, -26}}, {{0.5f, 1.4f, -1.2f}, {-1, 0.8f, 0.4f}},
      {{6, 1, 5}, {0.5f, 0.5f, -1}},        {{29, 3, -20}, {31, -1.5f, -22}},
      {{0, 0, 0}, {0.001f, 1, 0}},          {{0, 0, 0}, {0.3f, -0.2f, -1}, 12.0f}};
  for (const glm::vec3 offset : {glm::vec3(0.0f), glm::vec3(3000.0f, 200.0f, -4000.0f)}) {
    const Scene culled = culling_scene(false, offset);
    const Scene reference = culling_scene(true, offset);
    Renderer a(culled, 1), b(reference, 1);
    std::size_t box_culled = 0, reference_culled = 0;
    for (const View& view : views) {
      Camera cam = engine::look_at(offset + view.position, offset + view.target, {0, 1, 0}, 1.0f);
      cam.znear = 0.05f;
      cam.zfar = view.zfar;
      engine::RenderSettings rs;
      rs.width = 211;  // not a multiple of the tile size
      rs.height = 130;
      Frame fa, fb;
      a.render(cam, rs, fa);
      b.render(cam, rs, fb);
      EXPECT_EQ(a.stats().triangles_setup, b.stats().triangles_setup);
      box_culled += a.stats().triangles_box_culled;
      reference_culled += b.stats().triangles_box_culled;
      int drawn = 0;
      for (int y = 0; y < rs.height; ++y)
        for (int x = 0; x < rs.width; ++x) {
          const std::ptrdiff_t i = y * fa.stride() + x;
          drawn += std::isfinite(fa.depth()[i]) ? 1 : 0;
          for (int p = 0; p < 4; ++p)
            ASSERT_EQ(std::memcmp(&fa.plane(p)[i], &fb.plane(p)[i], sizeof(float)), 0)
                << "plane " << p << " at " << x << "," << y << ", camera at " << view.position.x
                << "," << view.position.y << "," << view.position.z << ", offset " << offset.x;
        }
      EXPECT_GT(drawn, 0);
    }
    // Not vacuous: the boxes did cull (the mesh behind, the floor's far parts), the
    // reference's far less (its clusters span the scene: culled where all of it is out of view).
    EXPECT_GT(box_culled, reference_culled + 20000) << reference_culled;
  }
}

}  // namespace
