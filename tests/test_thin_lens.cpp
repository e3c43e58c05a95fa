// The thin-lens ground truth against the thin-lens formula: a small light far behind the
// focus plane spreads into a disc whose diameter is the CoC that postfx computes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/renderer.h"
#include "engine/thin_lens.h"

namespace {

TEST(ThinLens, PointLightDiscHasTheThinLensDiameter) {
  constexpr int kSize = 400;
  constexpr float kF = 50.0f, kN = 1.0f, kFocus = 2.0f, kDistance = 20.0f, kSensor = 36.0f;
  // A square light 2 px wide at 20 m on the axis, seen against black (unlit: no sky).
  const float metres_per_px = kDistance * kSensor / (kSize * kF);
  const float h = 1.0f * metres_per_px;
  engine::Scene scene;
  engine::Material light;
  light.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  light.emissive = glm::vec3(50.0f);
  scene.materials.push_back(light);
  engine::Mesh m;
  m.positions = {
      {-h, -h, -kDistance}, {h, -h, -kDistance}, {h, h, -kDistance}, {-h, h, -kDistance}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.indices = {0, 1, 2, 0, 2, 3};
  m.material = 0;
  scene.meshes.push_back(m);

  engine::Camera camera;
  camera.forward = {0, 0, -1};
  camera.up = {0, 1, 0};
  camera.yfov = 2.0f * std::atan(kSensor / (2.0f * kF));  // square image: height = width
  engine::RenderSettings settings;
  settings.width = settings.height = kSize;
  settings.shading = engine::Shading::Unlit;
  const engine::ThinLensSettings lens{{kF, kN, kFocus, kSensor}, 1024};

  engine::Renderer renderer(scene, 2);
  engine::Frame frame;
  engine::render_thin_lens(renderer, camera, settings, lens, frame);

  double energy = 0, plateau = 0;
  int plateau_n = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float v = frame.red()[y * frame.stride() + x];
      energy += v;
      if (std::abs(x + 0.5 - kSize / 2.0) < 2.6 && std::abs(y + 0.5 - kSize / 2.0) < 2.6) {
        plateau += v;
        ++plateau_n;
      }
    }
  plateau /= plateau_n;
  // Energy / plateau is the disc's area whatever the light's size and the pixel filter.
  const double diameter = 2.0 * std::sqrt(energy / (3.14159265358979 * plateau));
  const double f = kF * 1e-3, aperture = f / kN;
  const double coc_mm =
      aperture * f * std::abs(kDistance - kFocus) / (kDistance * (kFocus - f)) * 1e3;
  const double expected = coc_mm / kSensor * kSize;
  EXPECT_NEAR(diameter, expected, 0.5) << "expected " << expected << " px";
  RecordProperty("disc_diameter_px", std::to_string(diameter));
  RecordProperty("thin_lens_coc_px", std::to_string(expected));
}

// A pinhole's samples sit at the lens centre, keeping the lens's jitters: jittered pinhole
// renders, anti-aliasing only.
TEST(ThinLens, PinholeSamplesSitAtTheLensCentre) {
  const engine::ThinLensSettings lens{{35.0f, 1.4f, 4.0f}, 64};
  const engine::ThinLensSettings pinhole{base::ThinLens::pinhole(35.0f, 4.0f), 64};
  const std::vector<engine::LensSample> a = engine::thin_lens_samples(lens);
  const std::vector<engine::LensSample> b = engine::thin_lens_samples(pinhole);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i].offset, glm::vec2(0.0f)) << i;
    EXPECT_EQ(b[i].jitter, a[i].jitter) << i;
  }
  EXPECT_EQ(pinhole.lens.coc_at_infinity_px(1920), 0.0);
}

}  // namespace
