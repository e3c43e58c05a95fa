// The renderer's SIMD light pass against its scalar reference, which is compiled from the same
// GLSL source as the GL renderer's light pass (engine/shaders/light_*.glsl).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>

#include "light_reference.h"
#include "raster.h"

namespace {

using engine::detail::kTileSize;

struct LightScene {
  engine::detail::LightPassInput in;
  std::vector<engine::Light> lights;
  std::unique_ptr<engine::detail::TileBuffers> tile;
};

LightScene make_setup(unsigned seed) {
  LightScene s;
  s.lights.resize(4);
  s.lights[0].type = engine::LightType::Directional;
  s.lights[0].direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.4f));
  s.lights[0].intensity = 3.0f;
  s.lights[0].color = {1.0f, 0.9f, 0.8f};
  s.lights[1].type = engine::LightType::Point;  // ranged: the window reaches zero in view
  s.lights[1].position = {0.5f, 1.0f, -3.0f};
  s.lights[1].intensity = 20.0f;
  s.lights[1].range = 4.0f;
  s.lights[2].type = engine::LightType::Point;  // unlimited
  s.lights[2].position = {-2.0f, 0.5f, -6.0f};
  s.lights[2].intensity = 40.0f;
  s.lights[2].color = {0.4f, 0.6f, 1.0f};
  s.lights[3].type = engine::LightType::Spot;  // the cone's edge crosses the view
  s.lights[3].position = {0.0f, 3.0f, -4.0f};
  s.lights[3].direction = glm::normalize(glm::vec3(0.1f, -1.0f, 0.0f));
  s.lights[3].intensity = 60.0f;
  s.lights[3].inner_cone = 0.2f;
  s.lights[3].outer_cone = 0.5f;

  auto& in = s.in;
  in.camera_position = {0.0f, 1.0f, 0.0f};
  in.forward = {0.0f, 0.0f, -1.0f};
  in.right = {0.6f, 0.0f, 0.0f};
  in.up = {0.0f, 0.6f, 0.0f};
  in.width = kTileSize;
  in.height = kTileSize;
  in.shading = engine::Shading::Lit;
  in.environment.exposure = 1.5f;
  in.lights = &s.lights;

  s.tile = std::make_unique<engine::detail::TileBuffers>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < kTileSize * kTileSize; ++i) {
    glm::vec3 n(u(rng) - 0.5f, u(rng), u(rng) - 0.3f);
    n = glm::normalize(n);
    for (int c = 0; c < 3; ++c) {
      s.tile->albedo[c][i] = u(rng);
      s.tile->normal[c][i] = n[c];
      s.tile->emissive[c][i] = u(rng) < 0.05f ? 2.0f * u(rng) : 0.0f;
    }
    s.tile->depth[i] =
        u(rng) < 0.1f ? std::numeric_limits<float>::infinity() : 1.0f + 8.0f * u(rng);
  }
  return s;
}

TEST(GlLightReference, SimdLightPassMatchesTheSharedShaderSource) {
  LightScene s = make_setup(11);
  engine::Frame frame(kTileSize, kTileSize);
  engine::detail::light_tile(s.in, *s.tile, 0, 0, kTileSize, kTileSize, frame);
  double worst = 0, brightest = 0;
  int sky = 0;
  for (int row = 0; row < kTileSize; ++row)
    for (int px = 0; px < kTileSize; ++px) {
      const int i = row * kTileSize + px;
      const auto& t = *s.tile;
      const glm::vec3 ref = engine::detail::lit_pixel_reference(
          s.in, px, row, t.depth[i], {t.albedo[0][i], t.albedo[1][i], t.albedo[2][i]},
          {t.normal[0][i], t.normal[1][i], t.normal[2][i]},
          {t.emissive[0][i], t.emissive[1][i], t.emissive[2][i]});
      const std::ptrdiff_t o = row * frame.stride() + px;
      const float simd[3] = {frame.red()[o], frame.green()[o], frame.blue()[o]};
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(simd[c] - ref[c]) / std::max(1.0, std::abs(double(ref[c])));
        worst = std::max(worst, d);
        brightest = std::max(brightest, double(ref[c]));
      }
      sky += std::isinf(t.depth[i]) ? 1 : 0;
    }
  std::printf(
      "SIMD light pass vs shared-source reference: max relative difference %.3g "
      "(brightest %.2f, %d sky pixels)\n",
      worst, brightest, sky);
  // The SIMD pass uses fused multiply-adds and a refined reciprocal square root.
  EXPECT_LE(worst, 1e-4);
  EXPECT_GT(brightest, 1.0);  // the lights reach the surfaces, not just the ambient
  EXPECT_GT(sky, 0);
}

// The comparison is sensitive: a reference with one light moved disagrees.
TEST(GlLightReference, AMovedLightIsDetected) {
  LightScene s = make_setup(12);
  engine::Frame frame(kTileSize, kTileSize);
  engine::detail::light_tile(s.in, *s.tile, 0, 0, kTileSize, kTileSize, frame);
  s.lights[2].position.x += 0.5f;
  double worst = 0;
  for (int row = 0; row < kTileSize; ++row)
    for (int px = 0; px < kTileSize; ++px) {
      const int i = row * kTileSize + px;
      const auto& t = *s.tile;
      const glm::vec3 ref = engine::detail::lit_pixel_reference(
          s.in, px, row, t.depth[i], {t.albedo[0][i], t.albedo[1][i], t.albedo[2][i]},
          {t.normal[0][i], t.normal[1][i], t.normal[2][i]},
          {t.emissive[0][i], t.emissive[1][i], t.emissive[2][i]});
      worst = std::max(worst, double(std::abs(frame.red()[row * frame.stride() + px] - ref.x)));
    }
  EXPECT_GT(worst, 1e-2);
}

}  // namespace
