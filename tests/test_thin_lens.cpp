// The thin-lens ground truth against the thin-lens formula: a small light far behind the
// focus plane spreads into a disc whose diameter is the CoC that postfx computes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "aperture_shape.h"
#include "base/lens.h"
#include "engine/renderer.h"
#include "engine/thin_lens.h"

namespace {

// The disc a small light at `distance` spreads into, measured on the ground truth, against
// the CoC formula postfx uses (base/lens.h): A f |S2 - S1| / (S2 S1) for a camera that keeps
// its pinhole framing. Returns the measured diameter in pixels.
// A square emissive light `width_px` wide on the axis at `distance`, seen against black
// (unlit: no sky), from a camera at the origin whose square image of `size` px shows it so.
struct AxisLight {
  engine::Scene scene;
  engine::Camera camera;
  engine::RenderSettings settings;
};
AxisLight axis_light(int size, float sensor_mm, float f_mm, float distance, float width_px) {
  AxisLight a;
  const float h = 0.5f * width_px * distance * sensor_mm / (size * f_mm);
  engine::Material light;
  light.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  light.emissive = glm::vec3(50.0f);
  a.scene.materials.push_back(light);
  engine::Mesh m;
  m.positions = {{-h, -h, -distance}, {h, -h, -distance}, {h, h, -distance}, {-h, h, -distance}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.indices = {0, 1, 2, 0, 2, 3};
  m.material = 0;
  a.scene.meshes.push_back(m);
  a.camera.forward = {0, 0, -1};
  a.camera.up = {0, 1, 0};
  a.camera.yfov = 2.0f * std::atan(sensor_mm / (2.0f * f_mm));  // square image: height = width
  a.settings.width = a.settings.height = size;
  a.settings.shading = engine::Shading::Unlit;
  return a;
}

double measured_disc_px(float f_mm, float n, float focus, float distance) {
  constexpr int kSize = 400;
  constexpr float kSensor = 36.0f;
  const AxisLight a = axis_light(kSize, kSensor, f_mm, distance, 2.0f);
  const engine::Scene& scene = a.scene;
  const engine::Camera& camera = a.camera;
  const engine::RenderSettings& settings = a.settings;
  const engine::ThinLensSettings lens{{f_mm, n, focus, kSensor}, 1024};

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
  return 2.0 * std::sqrt(energy / (3.14159265358979 * plateau));
}

// A small light's disc through a shaped aperture against the analytic one (the aperture
// upright behind the focus plane, turned 180 degrees before it, at the CoC's diameter): the
// IoU of the pixels above half the plateau.
double bladed_disc_iou(const base::Aperture& aperture, float distance) {
  constexpr int kSize = 256;
  constexpr float kSensor = 36.0f, kF = 50.0f, kN = 1.4f, kFocus = 2.0f;
  const AxisLight a = axis_light(kSize, kSensor, kF, distance, 1.0f);
  const engine::Scene& scene = a.scene;
  const engine::Camera& camera = a.camera;
  const engine::RenderSettings& settings = a.settings;
  base::ThinLens lens{kF, kN, kFocus, kSensor};
  lens.aperture = aperture;
  engine::Renderer renderer(scene, 2);
  engine::Frame frame;
  engine::render_thin_lens(renderer, camera, settings, {lens, 1024}, frame);

  const double r = 0.5 * lens.coc_at_infinity_px(kSize) * std::abs(1.0 - kFocus / distance);
  const double c = kSize / 2.0;
  double plateau = 0;
  int plateau_n = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (std::hypot(x + 0.5 - c, y + 0.5 - c) < 0.3 * r) {
        plateau += frame.red()[y * frame.stride() + x];
        ++plateau_n;
      }
  plateau /= plateau_n;
  double both = 0, either = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const bool lit = frame.red()[y * frame.stride() + x] > 0.5 * plateau;
      const bool in =
          testutil::inside_disc(aperture, (x + 0.5 - c) / r, (y + 0.5 - c) / r, distance < kFocus);
      both += lit && in;
      either += lit || in;
    }
  return both / either;
}

TEST(ThinLens, BladedPointLightDiscIsTheAperturePolygon) {
  struct Case {
    base::Aperture aperture;
    float distance;
  };
  // A far light (disc upright) and a near one (turned 180 degrees), an odd blade count so the
  // two differ, and an anamorphic round aperture.
  for (const Case& k : {Case{{5, 0, 1}, 20.0f}, Case{{5, 0, 1}, 1.0f}, Case{{6, 15, 1}, 20.0f},
                        Case{{0, 0, 1.5f}, 20.0f}}) {
    const double iou = bladed_disc_iou(k.aperture, k.distance);
    std::printf("%d blades at %.0f deg, ratio %.1f, light at %.0f m: IoU %.3f\n", k.aperture.blades,
                k.aperture.rotation_deg, k.aperture.ratio, k.distance, iou);
    EXPECT_GE(iou, 0.9) << k.aperture.blades << " blades, light at " << k.distance << " m";
  }
}

TEST(ThinLens, PointLightDiscHasTheCocOfAFramingKeepingCamera) {
  struct Case {
    float f_mm, n, focus, distance, tolerance_px;
  };
  // The second case focuses close, where the textbook formula's S1 / (S1 - f) is 20 % (43.4
  // px against 36.1): the test tells the two apart.
  for (const Case& c :
       {Case{50.0f, 1.0f, 2.0f, 20.0f, 0.5f}, Case{85.0f, 4.0f, 0.5f, 5.0f, 1.0f}}) {
    const double diameter = measured_disc_px(c.f_mm, c.n, c.focus, c.distance);
    const base::ThinLens lens{c.f_mm, c.n, c.focus, 36.0f};
    const double expected = lens.coc_at_infinity_px(400) * std::abs(1.0 - c.focus / c.distance);
    const double f = c.f_mm * 1e-3, a = f / c.n;
    const double by_formula =
        a * f * std::abs(c.distance - c.focus) / (c.distance * c.focus) / 0.036 * 400;
    EXPECT_NEAR(expected, by_formula, 1e-6);  // postfx's scale is the formula
    EXPECT_NEAR(diameter, expected, c.tolerance_px)
        << c.f_mm << " mm f/" << c.n << " at " << c.focus << " m: expected " << expected << " px";
    std::printf("%.0f mm f/%.0f focused at %.1f m, light at %.0f m: disc %.2f px, CoC %.2f px\n",
                c.f_mm, c.n, c.focus, c.distance, diameter, expected);
  }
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
