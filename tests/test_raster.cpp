// The software renderer against analytic answers: the fill rule (no pixel twice, none
// missed), clipping, perspective-correct depth and attributes, culling, alpha cut-outs,
// the Lambert term, and the same frame for any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <hwy/targets.h>

#include "base/srgb.h"
#include "engine/renderer.h"
#include "texture.h"  // engine/src: the texel format

namespace {

using engine::Camera;
using engine::Frame;
using engine::Mesh;
using engine::Renderer;
using engine::RenderSettings;
using engine::Scene;
using engine::Shading;

constexpr float kPi = 3.14159265358979f;

// Camera at the origin looking down -Z with a 90 degree vertical field of view: on the plane
// z = -1 a square frame spans x, y in [-1, 1].
Camera unit_camera() {
  Camera c;
  c.position = glm::vec3(0.0f);
  c.forward = glm::vec3(0.0f, 0.0f, -1.0f);
  c.up = glm::vec3(0.0f, 1.0f, 0.0f);
  c.yfov = kPi / 2.0f;
  c.znear = 0.01f;
  return c;
}

Mesh triangle_mesh(const std::vector<glm::vec3>& positions, int material = -1) {
  Mesh m;
  m.positions = positions;
  m.normals.assign(positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  for (std::uint32_t i = 0; i < positions.size(); ++i) m.indices.push_back(i);
  m.material = material;
  return m;
}

RenderSettings settings(int w, int h, Shading s = Shading::Unlit) {
  RenderSettings r;
  r.width = w;
  r.height = h;
  r.shading = s;
  return r;
}

bool covered(const Frame& f, int x, int y) {
  return std::isfinite(f.depth()[y * f.stride() + x]);
}

// Rotated grids of quads (two triangles each) that cover the whole frame, drawn one
// triangle at a time: each pixel centre must be covered exactly once.
TEST(Raster, FillRuleCoversEveryPixelExactlyOnce) {
  constexpr int kSize = 48;
  const float angles[] = {0.0f, 0.1f, 0.5f, kPi / 4.0f, 1.0f, kPi / 2.0f, 2.7f};
  for (const float angle : angles) {
    // Grid vertices on z = -1; spacing 0.37 frame units, offset so some fall on pixel centres.
    const int n = 12;
    const float spacing = 0.37f;
    const float c = std::cos(angle), s = std::sin(angle);
    std::vector<glm::vec3> grid;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float u = (static_cast<float>(i) - n / 2.0f) * spacing + 1.0f / kSize;
        const float v = (static_cast<float>(j) - n / 2.0f) * spacing;
        grid.emplace_back(c * u - s * v, s * u + c * v, -1.0f);
      }
    std::vector<int> count(kSize * kSize, 0);
    const auto at = [&](int i, int j) { return grid[static_cast<std::size_t>(j * (n + 1) + i)]; };
    int triangles = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::vec3 quad_tris[2][3] = {{at(i, j), at(i + 1, j), at(i + 1, j + 1)},
                                           {at(i, j), at(i + 1, j + 1), at(i, j + 1)}};
        for (const auto& tri : quad_tris) {
          Scene scene;
          scene.meshes.push_back(triangle_mesh({tri[0], tri[1], tri[2]}));
          Renderer renderer(scene, 1);
          Frame frame;
          renderer.render(unit_camera(), settings(kSize, kSize), frame);
          for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) count[y * kSize + x] += covered(frame, x, y) ? 1 : 0;
          ++triangles;
        }
      }
    int missed = 0, twice = 0;
    for (int v : count) {
      missed += v == 0;
      twice += v > 1;
    }
    EXPECT_EQ(missed, 0) << "angle " << angle << " (" << triangles << " triangles)";
    EXPECT_EQ(twice, 0) << "angle " << angle;
  }
}

// A rotated grid of triangles a third of a pixel across, most with no pixel centre in them:
// the set-up's box and facing tests must keep every one that holds a centre, so the grid
// leaves no hole; turned over, it is culled unless its material is double-sided.
TEST(Raster, SubPixelTrianglesLeaveNoHole) {
  constexpr int kSize = 48;
  const float pixel = 2.0f / kSize;  // frame units on z = -1
  const int n = 36;                  // 12 pixels across
  const float spacing = pixel / 3.0f, angle = 0.3f;
  const float c = std::cos(angle), s = std::sin(angle);
  const auto point = [&](int i, int j) {
    const float u = (static_cast<float>(i) - n / 2.0f) * spacing + 0.013f * pixel;
    const float v = (static_cast<float>(j) - n / 2.0f) * spacing + 0.007f * pixel;
    return glm::vec3(c * u - s * v, s * u + c * v, -1.0f);
  };
  for (const bool flipped : {false, true})
    for (const bool double_sided : {false, true}) {
      std::vector<glm::vec3> positions;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const glm::vec3 a = point(i, j), b = point(i + 1, j), d = point(i + 1, j + 1),
                          e = point(i, j + 1);
          for (const glm::vec3& p : flipped ? std::vector<glm::vec3>{a, d, b, a, e, d}
                                            : std::vector<glm::vec3>{a, b, d, a, d, e})
            positions.push_back(p);
        }
      Scene scene;
      scene.materials.push_back(engine::Material{});
      scene.materials[0].double_sided = double_sided;
      scene.meshes.push_back(triangle_mesh(positions, 0));
      Renderer renderer(scene, 2);
      Frame frame;
      renderer.render(unit_camera(), settings(kSize, kSize), frame);
      const bool drawn = !flipped || double_sided;
      int inside = 0, missed = 0, stray = 0;
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
          // The pixel centre in the grid's own (u, v), in pixels from its middle.
          const float px = -1.0f + (static_cast<float>(x) + 0.5f) * pixel;
          const float py = 1.0f - (static_cast<float>(y) + 0.5f) * pixel;
          const float u = (c * px + s * py) / pixel, v = (-s * px + c * py) / pixel;
          const float half = n * spacing / pixel / 2.0f;
          if (std::abs(u) < half - 0.5f && std::abs(v) < half - 0.5f) {
            ++inside;
            missed += drawn != covered(frame, x, y);
          } else if (std::abs(u) > half + 0.5f || std::abs(v) > half + 0.5f) {
            stray += covered(frame, x, y);
          }
        }
      EXPECT_GT(inside, 80);
      EXPECT_EQ(missed, 0) << "flipped " << flipped << ", double-sided " << double_sided;
      EXPECT_EQ(stray, 0) << "flipped " << flipped << ", double-sided " << double_sided;
    }
}

// A vertex exactly on a pixel centre and edges through pixel centres: the top-left rule
// decides, so two triangles sharing the edge still cover each centre once.
TEST(Raster, FillRuleOnPixelCentres) {
  constexpr int kSize = 16;
  const float p = 2.0f / kSize;  // one pixel in frame units
  // Pixel centre (4, 4) from the top-left is at x = -1 + 4.5 p, y = 1 - 4.5 p.
  const auto centre = [&](float px, float py) {
    return glm::vec3(-1.0f + (px + 0.5f) * p, 1.0f - (py + 0.5f) * p, -1.0f);
  };
  const glm::vec3 a = centre(2, 2), b = centre(12, 2), c = centre(12, 12), d = centre(2, 12);
  std::vector<int> count(kSize * kSize, 0);
  for (const auto& tri : {std::vector<glm::vec3>{a, d, c}, std::vector<glm::vec3>{a, c, b}}) {
    Scene scene;
    scene.meshes.push_back(triangle_mesh(tri));
    Renderer renderer(scene, 1);
    Frame frame;
    renderer.render(unit_camera(), settings(kSize, kSize), frame);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) count[y * kSize + x] += covered(frame, x, y) ? 1 : 0;
  }
  // The square from centre (2,2) to (12,12): top and left edges are in, bottom and right out.
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const int expected = (x >= 2 && x < 12 && y >= 2 && y < 12) ? 1 : 0;
      EXPECT_EQ(count[y * kSize + x], expected) << x << "," << y;
    }
}

// A floor under the camera, crossing the near plane and reaching far beyond the viewport:
// every pixel below the horizon sees the floor at the depth the ray-plane intersection gives.
TEST(Raster, ClippedFloorHasAnalyticDepth) {
  Scene scene;
  const float r = 1.0e4f;  // far outside the guard band in every direction
  scene.meshes.push_back(
      triangle_mesh({{-r, 0, r}, {r, 0, r}, {r, 0, -r}, {-r, 0, r}, {r, 0, -r}, {-r, 0, -r}}));
  for (auto& n : scene.meshes[0].normals) n = glm::vec3(0, 1, 0);
  Camera cam = engine::look_at({0.3f, 1.5f, 0.2f}, {1.0f, 0.5f, -4.0f}, {0, 1, 0}, 1.0f);
  cam.znear = 0.1f;
  constexpr int kW = 96, kH = 64;
  Renderer renderer(scene, 2);
  Frame frame;
  renderer.render(cam, settings(kW, kH), frame);
  const glm::vec3 right = glm::normalize(glm::cross(cam.forward, cam.up));
  const glm::vec3 up = glm::cross(right, cam.forward);
  const float t = std::tan(cam.yfov / 2), aspect = static_cast<float>(kW) / kH;
  int checked = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const float nx = (2.0f * (x + 0.5f) / kW - 1.0f) * t * aspect;
      const float ny = (1.0f - 2.0f * (y + 0.5f) / kH) * t;
      const glm::vec3 ray = cam.forward + nx * right + ny * up;  // unit forward component
      const float depth = frame.depth()[y * frame.stride() + x];
      if (ray.y >= -1e-3f) continue;  // horizon and sky: the floor's far end is 10 km away
      const float expected = -cam.position.y / ray.y;
      if (expected > 40.0f) continue;  // grazing: 1/256 pixel of snapping moves depth a lot
      EXPECT_NEAR(depth, expected, 1e-3f * expected) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, kW * kH / 3);
}

// Normals that differ at the vertices, interpolated across a steeply slanted quad: the
// result must be the world-space (perspective-correct) interpolation, not the screen one.
TEST(Raster, AttributesArePerspectiveCorrect) {
  Scene scene;
  // A quad on the plane x = 0.5 running from z = -0.6 to z = -20, seen at a grazing angle.
  const glm::vec3 p[4] = {{0.5f, -1, -0.6f}, {0.5f, -1, -20}, {0.5f, 1, -20}, {0.5f, 1, -0.6f}};
  const glm::vec3 n[4] = {{-1, 0, 0}, {0, 0, 1}, {0, 0, 1}, {-1, 0, 0}};
  Mesh m;
  m.positions.assign(p, p + 4);
  m.normals.assign(n, n + 4);
  m.indices = {0, 2, 1, 0, 3, 2};  // counter-clockwise from the camera
  scene.materials.push_back(engine::Material{});
  scene.materials[0].double_sided = true;
  m.material = 0;
  scene.meshes.push_back(m);
  constexpr int kSize = 64;
  Renderer renderer(scene, 1);
  Frame frame;
  renderer.render(unit_camera(), settings(kSize, kSize, Shading::Normal), frame);
  int checked = 0;
  double worst = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (!covered(frame, x, y)) continue;
      const float nx = 2.0f * (x + 0.5f) / kSize - 1.0f;
      const float depth = 0.5f / nx;  // the ray (nx, ny, -1) meets x = 0.5 at this depth
      const float z = -depth;
      const float s = (z - (-0.6f)) / (-20.0f - (-0.6f));  // 0 at the near edge, 1 at the far
      if (s < 0.01f || s > 0.99f) continue;
      const glm::vec3 expected = glm::normalize((1 - s) * n[0] + s * n[1]);
      const glm::vec3 got(frame.red()[y * frame.stride() + x],
                          frame.green()[y * frame.stride() + x],
                          frame.blue()[y * frame.stride() + x]);
      const glm::vec3 decoded = got * 2.0f - 1.0f;
      EXPECT_NEAR(frame.depth()[y * frame.stride() + x], depth, 2e-3f * depth);
      worst = std::max(worst, static_cast<double>(glm::length(decoded - expected)));
      ++checked;
    }
  EXPECT_GT(checked, 200);
  // Screen-space (affine) interpolation is off by up to ~0.5 here.
  EXPECT_LT(worst, 2e-3);
}

TEST(Raster, BackFacesCulledUnlessDoubleSided) {
  // Clockwise as seen from the camera: a back face.
  const std::vector<glm::vec3> tri = {{-0.5f, -0.5f, -1}, {0.0f, 0.5f, -1}, {0.5f, -0.5f, -1}};
  for (const bool double_sided : {false, true}) {
    Scene scene;
    scene.materials.push_back(engine::Material{});
    scene.materials[0].double_sided = double_sided;
    scene.meshes.push_back(triangle_mesh(tri, 0));
    for (auto& n : scene.meshes[0].normals) n = glm::vec3(0, 0, -1);  // agrees with the winding
    Renderer renderer(scene, 1);
    Frame frame;
    renderer.render(unit_camera(), settings(32, 32, Shading::Normal), frame);
    EXPECT_EQ(covered(frame, 16, 18), double_sided);
    if (double_sided) {  // the normal (-Z, away from the viewer) is flipped towards it
      EXPECT_NEAR(frame.blue()[18 * frame.stride() + 16], 1.0f, 1e-5f);
    }
  }
}

TEST(Raster, DegenerateTrianglesNeitherCrashNorDraw) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<std::vector<glm::vec3>> degenerate = {
      {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}},           // a point
      {{-1, -1, -1}, {0, 0, -1}, {1, 1, -1}},         // a line
      {{nan, 0, -1}, {1, 0, -1}, {0, 1, -1}},         // NaN
      {{-inf, -1, -1}, {inf, -1, -1}, {0, inf, -1}},  // infinities
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},              // in the eye's plane
  };
  for (const auto& tri : degenerate) {
    Scene scene;
    scene.meshes.push_back(triangle_mesh(tri));
    Renderer renderer(scene, 2);
    Frame frame;
    renderer.render(unit_camera(), settings(40, 30), frame);
    int drawn = 0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) drawn += covered(frame, x, y);
    EXPECT_EQ(drawn, 0) << tri[0].x << " " << tri[1].x;
  }
}

// Coordinates so large that float clipping loses all precision (1e30 m): whatever the
// clipped pieces become, nothing crashes or hangs, they stay on their plane (depth 2), and a
// proper triangle in front is untouched.
TEST(Raster, AbsurdCoordinatesStayContained) {
  Scene scene;
  scene.meshes.push_back(
      triangle_mesh({{-1e30f, -1e30f, -2}, {1e30f, -1e30f, -2}, {0, 1e30f, -2}}));
  scene.meshes.push_back(triangle_mesh({{-0.5f, -0.5f, -1}, {0.5f, -0.5f, -1}, {0, 0.5f, -1}}));
  Scene front_only;
  front_only.meshes.push_back(scene.meshes[1]);
  Renderer renderer(scene, 2), reference(front_only, 1);
  Frame frame, ref;
  renderer.render(unit_camera(), settings(40, 30), frame);
  reference.render(unit_camera(), settings(40, 30), ref);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const float d = frame.depth()[y * frame.stride() + x];
      if (covered(ref, x, y))
        EXPECT_NEAR(d, 1.0f, 1e-4f) << x << "," << y;
      else
        EXPECT_TRUE(std::isinf(d) || std::abs(d - 2.0f) < 1e-3f) << x << "," << y << ": " << d;
    }
}

// An alpha-masked quad with a transparent left half in front of a white wall.
TEST(Raster, AlphaMaskCutsOut) {
  Scene scene;
  engine::Image img;
  img.width = 2;
  img.height = 1;
  img.rgba = {255, 0, 0, 0, 255, 0, 0, 255};  // left texel transparent, right opaque
  scene.images.push_back(img);
  engine::Texture tex;
  tex.image = 0;
  tex.sampler.mag_linear = tex.sampler.min_linear = false;
  tex.sampler.mipmaps = false;
  tex.sampler.wrap_s = tex.sampler.wrap_t = engine::Wrap::ClampToEdge;
  scene.textures.push_back(tex);
  engine::Material masked;
  masked.base_color_texture.texture = 0;
  masked.alpha_mode = engine::AlphaMode::Mask;
  scene.materials.push_back(masked);
  Mesh quad = triangle_mesh(
      {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, -1, -1}, {1, 1, -1}, {-1, 1, -1}}, 0);
  quad.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 1}, {1, 0}, {0, 0}};
  scene.meshes.push_back(triangle_mesh({{-4, -4, -2}, {4, -4, -2}, {0, 4, -2}}));  // white wall
  scene.meshes.push_back(quad);
  Renderer renderer(scene, 1);
  Frame frame;
  renderer.render(unit_camera(), settings(32, 32), frame);
  for (int x = 0; x < 32; ++x) {
    const float depth = frame.depth()[16 * frame.stride() + x];
    const float red = frame.red()[16 * frame.stride() + x];
    if (x < 16) {
      EXPECT_NEAR(depth, 2.0f, 1e-4f) << x;  // the wall shows through
      EXPECT_NEAR(red, 1.0f, 1e-5f);
    } else {
      EXPECT_NEAR(depth, 1.0f, 1e-4f) << x;
      EXPECT_NEAR(frame.green()[16 * frame.stride() + x], 0.0f, 1e-6f);
    }
  }
}

// A white plane lit by a directional light at angle theta, seen from the light's direction
// (so the Blinn-Phong lobe, cos(theta)^64, is negligible): radiance = E cos(theta) / pi.
TEST(Raster, LambertCosineLaw) {
  for (const float theta : {0.9f, 1.2f}) {
    Scene scene;
    scene.meshes.push_back(triangle_mesh({{-50, 0, 50}, {50, 0, 50}, {0, 0, -50}}));
    for (auto& n : scene.meshes[0].normals) n = glm::vec3(0, 1, 0);
    engine::Light sun;
    sun.type = engine::LightType::Directional;
    sun.intensity = 3.0f;
    sun.direction = -glm::vec3(std::sin(theta), std::cos(theta), 0.0f);
    scene.lights.push_back(sun);
    const glm::vec3 eye = 5.0f * glm::vec3(std::sin(theta), std::cos(theta), 0.0f);
    Renderer renderer(scene, 1);
    Frame frame;
    RenderSettings s = settings(16, 16, Shading::Lit);
    s.environment.ambient = 0.0f;
    renderer.render(engine::look_at(eye, glm::vec3(0.0f), {0, 1, 0}, 0.2f), s, frame);
    const float expected = 3.0f * std::cos(theta) / kPi;
    EXPECT_NEAR(frame.red()[8 * frame.stride() + 8], expected, 2e-3f * expected) << theta;
  }
}

// Many random overlapping triangles, textured and alpha-masked: bit-identical frames for
// 1, 2 and 7 threads.
TEST(Raster, SameFrameForAnyThreadCount) {
  Scene scene;
  engine::Image img;
  img.width = img.height = 16;
  for (int i = 0; i < 256; ++i) {
    const std::uint8_t v = static_cast<std::uint8_t>((i * 37) & 255);
    img.rgba.insert(img.rgba.end(), {v, static_cast<std::uint8_t>(255 - v), 128,
                                     static_cast<std::uint8_t>(i % 3 ? 255 : 0)});
  }
  scene.images.push_back(img);
  scene.textures.push_back(engine::Texture{0, {}});
  engine::Material m;
  m.base_color_texture.texture = 0;
  m.alpha_mode = engine::AlphaMode::Mask;
  m.double_sided = true;
  scene.materials.push_back(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f), z(-12.0f, -0.5f);
  Mesh mesh;
  for (int t = 0; t < 3000; ++t)
    for (int k = 0; k < 3; ++k) {
      mesh.positions.emplace_back(u(rng), u(rng), z(rng));
      mesh.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), 3.0f)));
      mesh.uvs.emplace_back(u(rng), u(rng));
      mesh.indices.push_back(static_cast<std::uint32_t>(mesh.indices.size()));
    }
  mesh.material = 0;
  scene.meshes.push_back(mesh);
  engine::Light point;
  point.position = {0, 2, -2};
  point.intensity = 20.0f;
  scene.lights.push_back(point);
  Frame reference;
  {
    Renderer r(scene, 1);
    r.render(unit_camera(), settings(200, 120, Shading::Lit), reference);
  }
  for (const int threads : {2, 7}) {
    Renderer r(scene, threads);
    Frame frame;
    r.render(unit_camera(), settings(200, 120, Shading::Lit), frame);
    for (int p = 0; p < 4; ++p)
      for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 200; ++x) {
          const std::ptrdiff_t i = y * frame.stride() + x;
          ASSERT_EQ(std::memcmp(&frame.plane(p)[i], &reference.plane(p)[i], sizeof(float)), 0)
              << "threads " << threads << " plane " << p << " at " << x << "," << y;
        }
  }
}

}  // namespace

namespace {

// A textured, lit scene that exercises every SIMD kernel: coverage, alpha, gathers, light.
Scene textured_scene(engine::Wrap wrap, float uv_lo, float uv_hi, float depth,
                     bool cut_out = false) {
  Scene scene;
  engine::Image img;
  img.width = img.height = 64;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      img.rgba.insert(img.rgba.end(),
                      {static_cast<std::uint8_t>(x * 4), static_cast<std::uint8_t>(y * 4),
                       static_cast<std::uint8_t>(((x / 8 + y / 8) & 1) * 200 + 20),
                       static_cast<std::uint8_t>(cut_out ? ((x * 7 + y * 3) & 255) : 255)});
  scene.images.push_back(img);
  engine::Texture tex;
  tex.image = 0;
  tex.sampler.wrap_s = tex.sampler.wrap_t = wrap;
  scene.textures.push_back(tex);
  engine::Material m;
  m.base_color_texture.texture = 0;
  if (cut_out) m.alpha_mode = engine::AlphaMode::Mask;
  scene.materials.push_back(m);
  Mesh quad = triangle_mesh({{-1, -1, -depth},
                             {1, -1, -depth * 1.6f},
                             {1, 1, -depth * 1.6f},
                             {-1, -1, -depth},
                             {1, 1, -depth * 1.6f},
                             {-1, 1, -depth}},
                            0);
  quad.uvs = {{uv_lo, uv_hi}, {uv_hi, uv_hi}, {uv_hi, uv_lo},
              {uv_lo, uv_hi}, {uv_hi, uv_lo}, {uv_lo, uv_lo}};
  scene.meshes.push_back(quad);
  engine::Light sun;
  sun.type = engine::LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f));
  sun.intensity = 2.0f;
  scene.lights.push_back(sun);
  return scene;
}

// The texel format keeps what the 8-bit sRGB source holds: every code of every channel comes
// back from its colour word as the same code, off by at most half of texture.h's stated step
// (0.18 of the source's step for red and green, 0.36 for blue; measured 0.080 and 0.157).
TEST(Texture, ColourWordsKeepEverySrgbCode) {
  using engine::texture_detail::decode_colour;
  using engine::texture_detail::encode_colour;
  const auto linear = [](int code) {
    return base::srgb_to_linear(static_cast<float>(code) / 255.0f);
  };
  double worst[3] = {0, 0, 0};
  for (int code = 0; code < 256; ++code) {
    const float v = linear(code);
    const float step = code < 255 ? linear(code + 1) - v : v - linear(254);
    for (int c = 0; c < 3; ++c) {
      glm::vec3 colour(0.0f);
      colour[c] = v;
      const glm::vec3 back = decode_colour(encode_colour(colour));
      for (int other = 0; other < 3; ++other) {
        if (other != c) {
          ASSERT_EQ(back[other], 0.0f);
        }
      }
      ASSERT_EQ(static_cast<int>(std::lround(base::linear_to_srgb(back[c]) * 255.0f)), code)
          << "channel " << c;
      worst[c] = std::max(worst[c], std::abs(static_cast<double>(back[c]) - v) / step);
    }
  }
  RecordProperty("worst_red", std::to_string(worst[0]));
  RecordProperty("worst_blue", std::to_string(worst[2]));
  EXPECT_LE(worst[0], 0.09);
  EXPECT_LE(worst[1], 0.09);
  EXPECT_LE(worst[2], 0.18);
  EXPECT_GT(worst[2], worst[0]);  // blue's 10 bits really are coarser: the bits are where stated
}

// The material pass gathers texels for runs of pixels that share a gather-ready texture
// (repeat wrap) and samples one pixel at a time otherwise. Inside [0.25, 0.75] of uv, at
// footprints under two texels, repeat and mirrored-repeat read the same texels, so the two
// paths must agree.
TEST(Raster, GatherAndPerPixelTexturePathsAgree) {
  Frame gathered, per_pixel;
  for (const float depth : {1.2f, 3.0f}) {  // footprints below and above one texel
    Scene a = textured_scene(engine::Wrap::Repeat, 0.25f, 0.75f, depth);
    Scene b = textured_scene(engine::Wrap::MirroredRepeat, 0.25f, 0.75f, depth);
    Renderer ra(a, 1), rb(b, 1);
    ra.render(unit_camera(), settings(96, 96), gathered);
    rb.render(unit_camera(), settings(96, 96), per_pixel);
    int compared = 0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 96; ++x) {
        const std::ptrdiff_t i = y * gathered.stride() + x;
        if (!std::isfinite(gathered.depth()[i])) continue;
        for (int p = 0; p < 3; ++p)
          ASSERT_NEAR(gathered.plane(p)[i], per_pixel.plane(p)[i], 2e-5f)
              << "depth " << depth << " at " << x << "," << y;
        ++compared;
      }
    EXPECT_GT(compared, 500);
  }
}

// The same for alpha cut-outs: the raster's vector-wide alpha test (gathers) against the
// per-pixel callback. Only pixels whose alpha lies within rounding of the cutoff may differ.
TEST(Raster, GatherAndPerPixelAlphaTestsAgree) {
  for (const float depth : {1.2f, 3.0f}) {
    Scene a = textured_scene(engine::Wrap::Repeat, 0.25f, 0.75f, depth, true);
    Scene b = textured_scene(engine::Wrap::MirroredRepeat, 0.25f, 0.75f, depth, true);
    Renderer ra(a, 1), rb(b, 1);
    Frame fa, fb;
    ra.render(unit_camera(), settings(96, 96), fa);
    rb.render(unit_camera(), settings(96, 96), fb);
    int kept = 0, cut = 0, differ = 0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 96; ++x) {
        const std::ptrdiff_t i = y * fa.stride() + x;
        const bool ka = std::isfinite(fa.depth()[i]), kb = std::isfinite(fb.depth()[i]);
        differ += ka != kb;
        kept += ka;
        cut += !ka;
      }
    EXPECT_LE(differ, 3) << "depth " << depth;
    EXPECT_GT(kept, 200);  // the pattern really cuts: both outcomes occur often
    EXPECT_GT(cut, 200);
  }
}

// Every SIMD target this CPU runs against Highway's scalar target: coverage is integer and
// exact everywhere; colours differ only by rounding (FMA contraction, target math).
TEST(Raster, SimdTargetsAgreeWithScalar) {
  const std::int64_t compiled = HWY_SCALAR | HWY_SSE4 | HWY_AVX2 | HWY_AVX3;
  const std::int64_t supported = hwy::SupportedTargets() & compiled;
  Scene scene = textured_scene(engine::Wrap::Repeat, -1.5f, 2.5f, 1.5f);
  // And a fine grid behind it, tilted, of triangles a pixel or two across: vectors of many
  // triangles, which the G-buffer resolves triangle by triangle with per-pixel rounding.
  Mesh fine;
  const int n = 90;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float s = static_cast<float>(i) / n, t = static_cast<float>(j) / n;
      fine.positions.emplace_back(-2.0f + 4.0f * s, -2.0f + 4.0f * t, -2.5f - 1.5f * s);
      fine.normals.push_back(
          glm::normalize(glm::vec3(std::sin(9.0f * s), std::cos(7.0f * t), 2.0f)));
      fine.uvs.emplace_back(5.0f * s, 3.0f * t);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto at = [&](int a, int b) { return static_cast<std::uint32_t>(b * (n + 1) + a); };
      fine.indices.insert(fine.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i, j + 1)});
    }
  fine.material = 0;
  scene.meshes.push_back(fine);
  const auto render_with = [&](std::int64_t target) {
    hwy::SetSupportedTargetsForTest(target);
    Renderer r(scene, 2);
    Frame f;
    r.render(unit_camera(), settings(101, 77, Shading::Lit), f);
    hwy::SetSupportedTargetsForTest(0);
    return f;
  };
  const Frame reference = render_with(HWY_SCALAR);
  int targets = 0;
  for (std::int64_t t = supported & ~std::int64_t{HWY_SCALAR}; t != 0; t &= t - 1) {
    const std::int64_t target = t & -t;
    const Frame f = render_with(target);
    for (int y = 0; y < 77; ++y)
      for (int x = 0; x < 101; ++x) {
        const std::ptrdiff_t i = y * f.stride() + x;
        ASSERT_EQ(std::isfinite(f.depth()[i]), std::isfinite(reference.depth()[i]))
            << hwy::TargetName(target) << " coverage at " << x << "," << y;
        for (int p = 0; p < 4; ++p) {
          const float a = f.plane(p)[i], b = reference.plane(p)[i];
          if (std::isinf(a) && std::isinf(b)) continue;
          ASSERT_NEAR(a, b, 1e-4f * std::max(1.0f, std::abs(b)))
              << hwy::TargetName(target) << " plane " << p << " at " << x << "," << y;
        }
      }
    ++targets;
  }
  RecordProperty("targets_compared", targets);
}

}  // namespace

namespace {

// The centroid (x, y) of the covered pixels.
glm::dvec2 coverage_centroid(const Frame& f) {
  glm::dvec2 sum(0.0);
  double n = 0;
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x)
      if (std::isfinite(f.depth()[y * f.stride() + x])) {
        sum += glm::dvec2(x + 0.5, y + 0.5);
        n += 1;
      }
  return n > 0 ? sum / n : glm::dvec2(-1.0);
}

// The thin-lens ground truth's camera: with the eye moved across the aperture and the
// frustum sheared, a square on the focus plane stays put, one twice as far moves by the
// parallax the lens offset predicts, and jitter moves the whole image by its pixels.
TEST(Raster, LensShiftKeepsTheFocusPlaneAndJitterMovesTheImage) {
  constexpr int kSize = 128;
  const float focus = 2.0f;
  const auto square_at = [](float distance) {
    const float h = 0.1f * distance;  // the same size on screen at any distance
    Scene scene;
    scene.meshes.push_back(triangle_mesh({{-h, -h, -distance},
                                          {h, -h, -distance},
                                          {h, h, -distance},
                                          {-h, -h, -distance},
                                          {h, h, -distance},
                                          {-h, h, -distance}}));
    return scene;
  };
  const auto centroid = [&](const Scene& scene, glm::vec2 lens, glm::vec2 jitter) {
    Renderer r(scene, 1);
    Frame f;
    RenderSettings s = settings(kSize, kSize);
    s.lens_offset = lens;
    s.focus_distance = focus;
    s.jitter = jitter;
    r.render(unit_camera(), s, f);
    return coverage_centroid(f);
  };
  const Scene on_plane = square_at(focus), far = square_at(2.0f * focus);
  const glm::vec2 lens(0.5f, -0.25f);  // moves the far square by whole pixels: (8, 4)
  const glm::dvec2 still = centroid(on_plane, {0, 0}, {0, 0});
  EXPECT_NEAR(still.x, kSize / 2.0, 1e-9);
  const glm::dvec2 shifted = centroid(on_plane, lens, {0, 0});
  EXPECT_NEAR(shifted.x, still.x, 0.05);
  EXPECT_NEAR(shifted.y, still.y, 0.05);
  // A point at distance d seen from an eye moved by o, with the plane F fixed, moves on
  // screen by o (1/F - 1/d) in units of the half-frame at distance 1 (90 degree fov).
  const glm::dvec2 far_still = centroid(far, {0, 0}, {0, 0});
  const glm::dvec2 far_shifted = centroid(far, lens, {0, 0});
  const double half = kSize / 2.0;
  const double k = (1.0 / focus - 1.0 / (2.0 * focus)) * half;
  EXPECT_NEAR(far_shifted.x - far_still.x, lens.x * k, 0.5);
  EXPECT_NEAR(far_shifted.y - far_still.y, -lens.y * k, 0.5);  // rows run downwards
  const glm::dvec2 jittered = centroid(on_plane, {0, 0}, {3.0f, -2.0f});
  EXPECT_NEAR(jittered.x - still.x, 3.0, 0.05);
  EXPECT_NEAR(jittered.y - still.y, -2.0, 0.05);
}

}  // namespace
