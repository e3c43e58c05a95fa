// The thin-lens ground truth against the thin-lens formula: a small light far behind the
// focus plane spreads into a disc whose diameter is the CoC that postfx computes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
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
  // two differ, and an anamorphic round aperture. The discs are small (the 5-bladed one about
  // 2.9 px in radius), so pixels at the outline bound the IoU: converged (4096 and 8192
  // samples) the far pentagon's is 0.889 and the near one's 0.923; a round disc in a
  // pentagon's place would be near 0.76, the areas' ratio.
  for (const Case& k : {Case{{5, 0, 1}, 20.0f}, Case{{5, 0, 1}, 1.0f}, Case{{6, 15, 1}, 20.0f},
                        Case{{0, 0, 1.5f}, 20.0f}}) {
    const double iou = bladed_disc_iou(k.aperture, k.distance);
    std::printf("%d blades at %.0f deg, ratio %.1f, light at %.0f m: IoU %.3f\n", k.aperture.blades,
                k.aperture.rotation_deg, k.aperture.ratio, k.distance, iou);
    EXPECT_GE(iou, 0.88) << k.aperture.blades << " blades, light at " << k.distance << " m";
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

// The sample order is progressive: every power-of-2 prefix of the aperture points and of the
// jitters is a (0,m,2)-net (each box of area 2^-m with power-of-2 sides holds exactly one
// point), and a shorter list is the start of a longer one.
TEST(ThinLens, EveryPowerOfTwoPrefixIsStratifiedInEveryBoxShape) {
  const engine::ThinLensSettings lens{{35.0f, 1.4f, 4.0f}, 2048};
  const std::vector<engine::LensSample> all = engine::thin_lens_samples(lens);
  ASSERT_EQ(all.size(), 2048u);
  // Another sequence (a convergence check's reference) is stratified too, and shares none of
  // the first's points.
  const std::vector<engine::LensSample> other = engine::thin_lens_samples({lens.lens, 2048, 1});
  ASSERT_EQ(other.size(), 2048u);
  std::size_t shared = 0;
  for (std::size_t k = 0; k < all.size(); ++k)
    shared += other[k].aperture_uv == all[k].aperture_uv || other[k].jitter == all[k].jitter;
  EXPECT_LT(shared, 4u);
  for (int m = 0; m <= 11; ++m) {
    const std::size_t n = std::size_t{1} << m;
    for (int which = 0; which < 4; ++which)  // aperture, jitter; of each sequence
      for (int i = 0; i <= m; ++i) {         // boxes 2^-i wide and 2^-(m-i) high
        const int columns = 1 << i, rows = 1 << (m - i);
        std::vector<int> count(n, 0);
        for (std::size_t k = 0; k < n; ++k) {
          const std::vector<engine::LensSample>& list = which < 2 ? all : other;
          const glm::vec2 p =
              which % 2 == 0 ? list[k].aperture_uv : list[k].jitter + glm::vec2(0.5f);
          ASSERT_TRUE(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f) << k;
          const int cx = static_cast<int>(p.x * static_cast<float>(columns));
          const int cy = static_cast<int>(p.y * static_cast<float>(rows));
          ++count[static_cast<std::size_t>(cy * columns + cx)];
        }
        for (std::size_t b = 0; b < n; ++b)
          ASSERT_EQ(count[b], 1) << (which % 2 == 0 ? "aperture" : "jitter") << " of sequence "
                                 << which / 2 << ", first " << n << " samples, boxes " << columns
                                 << "x" << rows << ", box " << b;
      }
  }
  // The lens and the jitter follow different sequences: a sample's jitter is not its aperture
  // point (their correlation over the samples is small).
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (const engine::LensSample& k : all) {
    const double x = k.aperture_uv.x, y = k.jitter.x + 0.5;
    sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
  }
  const double n = static_cast<double>(all.size());
  const double r = (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
  EXPECT_LT(std::abs(r), 0.1);
  // The list of 512 is the first 512 of the list of 2048.
  const std::vector<engine::LensSample> part = engine::thin_lens_samples({lens.lens, 512});
  ASSERT_EQ(part.size(), 512u);
  for (std::size_t k = 0; k < part.size(); ++k) {
    EXPECT_EQ(part[k].offset, all[k].offset) << k;
    EXPECT_EQ(part[k].jitter, all[k].jitter) << k;
  }
}

// Samples render in parallel, one per thread, but each pixel's sum runs in sample order: the
// truth is the same, bit for bit, with 1, 2 or 3 render threads, and an odd sample count
// (a last round that does not fill every thread) changes nothing.
TEST(ThinLens, TruthDoesNotDependOnTheThreadCount) {
  const AxisLight a = axis_light(96, 36.0f, 50.0f, 6.0f, 3.0f);
  const engine::ThinLensSettings lens{{50.0f, 1.4f, 2.0f, 36.0f}, 37};
  std::vector<engine::Frame> frames(3);
  for (int t = 1; t <= 3; ++t) {
    engine::Renderer renderer(a.scene, t);
    int calls = 0, last = 0;
    engine::render_thin_lens(renderer, a.camera, a.settings, lens, frames[t - 1],
                             [&](int done, int total) {
                               EXPECT_EQ(total, 37);
                               EXPECT_GT(done, last);
                               last = done;
                               ++calls;
                             });
    EXPECT_EQ(last, 37) << t << " threads";
    EXPECT_GE(calls, 37 / t) << t << " threads";
  }
  double energy = 0;
  for (int t = 1; t < 3; ++t)
    for (int c = 0; c < 4; ++c)
      for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x) {
          const std::ptrdiff_t i = y * frames[0].stride() + x;
          ASSERT_EQ(frames[t].plane(c)[i], frames[0].plane(c)[i])
              << t + 1 << " threads, plane " << c << " at " << x << "," << y;
          if (c == 0 && t == 1) energy += frames[0].plane(c)[i];
        }
  EXPECT_GT(energy, 0.0);  // the light is in the frame
}

// A failing progress callback stops the render on every thread and comes out of
// render_thin_lens (no worker is left waiting).
TEST(ThinLens, AFailingProgressCallbackStopsEveryThread) {
  const AxisLight a = axis_light(64, 36.0f, 50.0f, 6.0f, 3.0f);
  engine::Renderer renderer(a.scene, 2);
  engine::Frame frame;
  int calls = 0;
  EXPECT_THROW(engine::render_thin_lens(renderer, a.camera, a.settings,
                                        {{50.0f, 1.4f, 2.0f, 36.0f}, 64}, frame,
                                        [&](int, int) {
                                          if (++calls == 3) throw std::runtime_error("stop");
                                        }),
               std::runtime_error);
  EXPECT_EQ(calls, 3);
}

}  // namespace
