// The evaluation metrics: PSNR and SSIM on known cases, and the halo band, which must
// score the seed's failure mode: a sharp subject bleeding onto the blurred background
// behind it is worse for the Gaussian (no depth-aware weights) than for the Poisson gather
// with the seed's weights, measured against the thin-lens ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "aperture_shape.h"
#include "base/srgb.h"
#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "eval/fields.h"
#include "eval/metrics.h"
#include "eval/presets.h"
#include "postfx/dof.h"
#include "postfx/methods.h"

namespace {

postfx::RgbImage constant(int w, int h, float v) {
  postfx::RgbImage img(w, h);
  for (auto& p : img.c) p.fill(v);
  return img;
}

TEST(Metrics, PsnrOfKnownErrors) {
  const postfx::RgbImage ref = constant(32, 16, 0.5f), same = constant(32, 16, 0.5f);
  const eval::Mask all = eval::everything(32, 16);
  EXPECT_TRUE(std::isinf(eval::psnr_linear(same.view(), ref.view(), all)));
  // An error of 0.05 everywhere against a peak of 0.5: 10 log10(0.25 / 0.0025) = 20 dB.
  const postfx::RgbImage off = constant(32, 16, 0.55f);
  EXPECT_NEAR(eval::psnr_linear(off.view(), ref.view(), all), 20.0, 1e-3);
  // Tone-mapped: both clamp to 1 above white, so an error up there does not count.
  const postfx::RgbImage bright = constant(32, 16, 3.0f), brighter = constant(32, 16, 5.0f);
  EXPECT_TRUE(std::isinf(eval::psnr_srgb(brighter.view(), bright.view(), all)));
  EXPECT_LT(eval::psnr_linear(brighter.view(), bright.view(), all), 10.0);
}

TEST(Metrics, SsimIsOneForEqualImagesAndFallsWithNoise) {
  postfx::RgbImage ref(48, 48), noisy(48, 48);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  postfx::RgbImage noisier(48, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = 0.2f + 0.6f * ((x / 6 + y / 6) % 2);
        ref.c[c].at(x, y) = v;
        const float n = noise(rng);
        noisy.c[c].at(x, y) = v + n;
        noisier.c[c].at(x, y) = v + 4.0f * n;
      }
  const eval::Mask all = eval::everything(48, 48);
  EXPECT_NEAR(eval::ssim(ref.view(), ref.view(), all), 1.0, 1e-9);
  const double s = eval::ssim(noisy.view(), ref.view(), all);
  const double s4 = eval::ssim(noisier.view(), ref.view(), all);
  EXPECT_LT(s, 0.99);
  EXPECT_LT(s4, s - 0.1);
  EXPECT_GT(s4, 0.0);
}

// The SSIM map, filtered as rows then columns, against the definition: each pixel's 11x11
// window summed directly, the border clamped. Random images, a size that is not a multiple of
// anything, and a region that is part of the image.
TEST(Metrics, SeparableSsimMapMatchesTheDirectWindow) {
  constexpr int kW = 37, kH = 23;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(-0.1f, 1.3f);  // some clamp at 0 and 1
  postfx::RgbImage a(kW, kH), b(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (int c = 0; c < 3; ++c) {
        a.c[c].at(x, y) = value(rng);
        b.c[c].at(x, y) = value(rng);
      }
  const auto luma = [](const postfx::RgbImage& img, int x, int y) {
    const auto enc = [](float v) { return base::linear_to_srgb(std::clamp(v, 0.0f, 1.0f)); };
    return 0.2126 * enc(img.c[0].at(x, y)) + 0.7152 * enc(img.c[1].at(x, y)) +
           0.0722 * enc(img.c[2].at(x, y));
  };
  double weights[11], total = 0;
  for (int i = -5; i <= 5; ++i) total += weights[i + 5] = std::exp(-i * i / (2 * 1.5 * 1.5));
  const std::vector<double> map = eval::SsimReference(b.view()).map(a.view());
  ASSERT_EQ(map.size(), static_cast<std::size_t>(kW * kH));
  eval::Mask left{kW, kH, std::vector<std::uint8_t>(kW * kH, 0)};
  double left_sum = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double ma = 0, mb = 0, saa = 0, sbb = 0, sab = 0;
      for (int dy = -5; dy <= 5; ++dy)
        for (int dx = -5; dx <= 5; ++dx) {
          const int xx = std::clamp(x + dx, 0, kW - 1), yy = std::clamp(y + dy, 0, kH - 1);
          const double wt = weights[dx + 5] * weights[dy + 5] / (total * total);
          const double va = luma(a, xx, yy), vb = luma(b, xx, yy);
          ma += wt * va;
          mb += wt * vb;
          saa += wt * va * va;
          sbb += wt * vb * vb;
          sab += wt * va * vb;
        }
      const double c1 = 1e-4, c2 = 9e-4;
      const double expected = ((2 * ma * mb + c1) * (2 * (sab - ma * mb) + c2)) /
                              ((ma * ma + mb * mb + c1) * (saa - ma * ma + sbb - mb * mb + c2));
      EXPECT_NEAR(map[static_cast<std::size_t>(y) * kW + x], expected, 1e-12) << x << "," << y;
      if (x < kW / 3) {
        left.in[static_cast<std::size_t>(y) * kW + x] = 1;
        left_sum += expected;
      }
    }
  EXPECT_NEAR(eval::mean_over(map, left), left_sum / static_cast<double>(left.count()), 1e-12);
  EXPECT_NEAR(eval::ssim(a.view(), b.view(), left), eval::mean_over(map, left), 1e-15);
}

// A sharp square in focus at 2 m before a bright striped wall at 8 m.
engine::Scene halo_scene() {
  engine::Scene scene;
  engine::Material dark, stripes;
  dark.base_color = glm::vec4(0.02f, 0.02f, 0.02f, 1.0f);
  stripes.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  stripes.emissive = glm::vec3(1.0f);
  scene.materials = {dark, stripes};
  const auto quad = [](float half_w, float half_h, float z, int material) {
    engine::Mesh m;
    m.positions = {
        {-half_w, -half_h, z}, {half_w, -half_h, z}, {half_w, half_h, z}, {-half_w, half_h, z}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material = material;
    return m;
  };
  scene.meshes.push_back(quad(0.25f, 0.25f, -2.0f, 0));
  scene.meshes.push_back(quad(20.0f, 20.0f, -8.0f, 1));
  return scene;
}

TEST(Metrics, HaloBandScoresTheHaloFix) {
  constexpr int kW = 192, kH = 128;
  const engine::Scene scene = halo_scene();
  engine::Camera camera;
  camera.forward = {0, 0, -1};
  camera.up = {0, 1, 0};
  const float f_mm = 100.0f, sensor = 36.0f;  // a 15 px CoC on the wall
  camera.yfov = 2.0f * std::atan(sensor * kH / kW / (2.0f * f_mm));
  engine::RenderSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.shading = engine::Shading::Unlit;
  engine::Renderer renderer(scene, 2);
  engine::Frame sharp, truth;
  renderer.render(camera, settings, sharp);
  const engine::ThinLensSettings lens{{f_mm, 1.4f, 2.0f, sensor}, 256};
  engine::render_thin_lens(renderer, camera, settings, lens, truth);

  const postfx::ConstImageView depth = sharp.depth_view();
  const auto run = [&](const std::string& method, const postfx::MethodParams& params,
                       eval::Mask* band) {
    postfx::DofSettings s;
    s.coc.lens = {f_mm, 1.4f, 2.0f, sensor};
    s.method = method;
    s.params = params;
    s.threads = 1;
    postfx::DepthOfField dof(s);
    postfx::RgbImage out(kW, kH);
    dof.apply(sharp.color(), depth, out.view());
    if (band) {
      postfx::Plane coc(kW, kH);
      postfx::coc_map(s.coc, depth, coc.view());
      *band = eval::halo_band(depth, coc.view(), 8);
    }
    return eval::psnr_linear(out.view(), truth.color(), *band);
  };
  eval::Mask band;
  const double poisson = run("poisson", {}, &band);
  ASSERT_GT(band.count(), 500u);  // the band exists: background around the square
  const double poisson_plain = run("poisson", {{"halo-fix", 0}}, &band);
  const double gaussian = run("gaussian", {}, &band);
  RecordProperty("halo_band_psnr_poisson_depth_aware", std::to_string(poisson));
  RecordProperty("halo_band_psnr_poisson_plain", std::to_string(poisson_plain));
  RecordProperty("halo_band_psnr_gaussian", std::to_string(gaussian));
  EXPECT_GT(poisson, gaussian + 1.0);
  EXPECT_GT(poisson, poisson_plain);
}

// A camera at the origin looking down -z, framed for a lens of f_mm on a 36 mm sensor.
engine::Camera pinhole(int w, int h, float f_mm) {
  engine::Camera camera;
  camera.forward = {0, 0, -1};
  camera.up = {0, 1, 0};
  camera.yfov = 2.0f * std::atan(36.0f * h / w / (2.0f * f_mm));
  return camera;
}

engine::Mesh quad_at(glm::vec2 lo, glm::vec2 hi, float z, int material) {
  engine::Mesh m;
  m.positions = {{lo.x, lo.y, z}, {hi.x, lo.y, z}, {hi.x, hi.y, z}, {lo.x, hi.y, z}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.indices = {0, 1, 2, 0, 2, 3};
  m.material = material;
  return m;
}

engine::Material emissive(glm::vec3 e) {
  engine::Material m;
  m.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.emissive = e;
  return m;
}

struct Lens {
  float f_mm, f_number, focus_m;
};

postfx::RgbImage apply_dof(const engine::Frame& sharp, const Lens& lens, const std::string& method,
                           const postfx::MethodParams& params, postfx::Plane* coc = nullptr) {
  postfx::DofSettings s;
  s.coc.lens = {lens.f_mm, lens.f_number, lens.focus_m, 36.0f};
  s.method = method;
  s.params = params;
  s.threads = 1;
  postfx::DepthOfField dof(s);
  postfx::RgbImage out(sharp.width(), sharp.height());
  dof.apply(sharp.color(), sharp.depth_view(), out.view());
  if (coc) {
    *coc = postfx::Plane(sharp.width(), sharp.height());
    postfx::coc_map(s.coc, sharp.depth_view(), coc->view());
  }
  return out;
}

// The scene's unlit pinhole frame and its thin-lens ground truth with `samples` lens samples.
struct SharpAndTruth {
  engine::Frame sharp, truth;
};
SharpAndTruth render_sharp_and_truth(const engine::Scene& scene, int w, int h, const Lens& lens,
                                     int samples) {
  const engine::Camera camera = pinhole(w, h, lens.f_mm);
  engine::RenderSettings settings;
  settings.width = w;
  settings.height = h;
  settings.shading = engine::Shading::Unlit;
  engine::Renderer renderer(scene, 2);
  SharpAndTruth out;
  renderer.render(camera, settings, out.sharp);
  engine::render_thin_lens(renderer, camera, settings,
                           {{lens.f_mm, lens.f_number, lens.focus_m}, samples}, out.truth);
  return out;
}

// One small, very bright light 20 m away before a dark wall, the lens focused at 2 m: its
// bokeh should be a disc of the thin-lens diameter (about 24 px here).
TEST(Metrics, BokehShapeCatchesLopsidedPoissonAndOneComponentRipple) {
  constexpr int kW = 256, kH = 160;
  const Lens lens{100.0f, 1.4f, 2.0f};
  engine::Scene scene;
  scene.materials = {emissive(glm::vec3(0.01f)), emissive(glm::vec3(200.0f))};
  scene.meshes.push_back(quad_at({-40, -40}, {40, 40}, -40.0f, 0));
  scene.meshes.push_back(quad_at({-0.03f, -0.03f}, {0.03f, 0.03f}, -20.0f, 1));
  const auto [sharp, truth] = render_sharp_and_truth(scene, kW, kH, lens, 1024);
  postfx::Plane coc;
  const postfx::RgbImage circular3 = apply_dof(sharp, lens, "circular", {{"components", 3}}, &coc);
  const std::vector<eval::Highlight> lights = eval::find_highlights(sharp.color(), coc.view());
  ASSERT_EQ(lights.size(), 1u);
  const eval::Highlight& light = lights[0];
  EXPECT_NEAR(light.x, kW / 2.0f, 1.0f);
  EXPECT_NEAR(light.diameter_px, 24.0f, 3.0f);

  const std::vector<double> truth_profile = eval::radial_profile(truth.color(), light);
  const auto shape_of = [&](const postfx::ConstRgbView& img) {
    return eval::bokeh_shape(img, light, truth_profile);
  };
  const eval::BokehShape ideal = shape_of(truth.color());
  const eval::BokehShape circ3 = shape_of(circular3.view());
  const eval::BokehShape circ1 =
      shape_of(apply_dof(sharp, lens, "circular", {{"components", 1}}).view());
  const eval::BokehShape poisson12 =
      shape_of(apply_dof(sharp, lens, "poisson", {{"points", 12}}).view());
  const eval::BokehShape poisson64 =
      shape_of(apply_dof(sharp, lens, "poisson", {{"points", 64}}).view());
  const eval::BokehShape gauss = shape_of(apply_dof(sharp, lens, "gaussian", {}).view());
  for (const auto& [name, s] :
       std::vector<std::pair<std::string, eval::BokehShape>>{{"truth", ideal},
                                                             {"circular3", circ3},
                                                             {"circular1", circ1},
                                                             {"poisson12", poisson12},
                                                             {"poisson64", poisson64},
                                                             {"gaussian", gauss}}) {
    RecordProperty(name + "_iou", std::to_string(s.iou));
    RecordProperty(name + "_asymmetry", std::to_string(s.asymmetry));
    RecordProperty(name + "_ripple", std::to_string(s.ripple));
    RecordProperty(name + "_edge", std::to_string(s.edge_error));
    std::printf("%-10s IoU %.3f asymmetry %.3f ripple %.3f edge %.3f\n", name.c_str(), s.iou,
                s.asymmetry, s.ripple, s.edge_error);
  }
  // Against the truth's own disc: the truth matches itself, half its light is half the energy
  // in the same shape, and a method's score tells its energy and shape apart.
  const eval::HighlightMatch self = eval::match_highlight(truth.color(), truth.color(), light);
  EXPECT_DOUBLE_EQ(self.energy_ratio, 1.0);
  EXPECT_DOUBLE_EQ(self.iou, 1.0);
  postfx::RgbImage dimmed(kW, kH);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) dimmed.c[c].at(x, y) = 0.5f * truth.color().c[c].at(x, y);
  const eval::HighlightMatch half = eval::match_highlight(dimmed.view(), truth.color(), light);
  EXPECT_NEAR(half.energy_ratio, 0.5, 1e-3);
  EXPECT_GT(half.iou, 0.99);
  const eval::HighlightMatch gauss_match =
      eval::match_highlight(apply_dof(sharp, lens, "gaussian", {}).view(), truth.color(), light);
  const eval::HighlightMatch circ3_match =
      eval::match_highlight(circular3.view(), truth.color(), light);
  std::printf("against the truth: circular3 energy %.3f IoU %.3f, gaussian energy %.3f IoU %.3f\n",
              circ3_match.energy_ratio, circ3_match.iou, gauss_match.energy_ratio, gauss_match.iou);
  EXPECT_LT(gauss_match.iou, circ3_match.iou - 0.1);
  // The layered method draws the highlight as a whole disc at its energy (its splat): the
  // light the sharp frame holds (the pinhole raster covers the 2 px light by whole pixels, so
  // it holds somewhat less light than the truth's jittered samples do).
  const eval::HighlightMatch layered_match =
      eval::match_highlight(apply_dof(sharp, lens, "layered", {}).view(), truth.color(), light);
  const double sharp_energy =
      eval::match_highlight(sharp.color(), truth.color(), light).energy_ratio;
  std::printf("against the truth: layered energy %.3f IoU %.3f; the sharp frame's energy %.3f\n",
              layered_match.energy_ratio, layered_match.iou, sharp_energy);
  EXPECT_NEAR(layered_match.energy_ratio, sharp_energy, 0.02 * sharp_energy);
  EXPECT_GT(layered_match.iou, circ3_match.iou);
  // The ground truth is the disc.
  EXPECT_GT(ideal.iou, 0.85);
  EXPECT_LT(ideal.asymmetry, 0.05);
  // Lopsided Poisson bokeh: few points, energy unevenly spread around the centre.
  EXPECT_GT(poisson12.asymmetry, 2.0 * std::max(circ3.asymmetry, 0.02));
  EXPECT_LT(poisson12.iou, circ3.iou - 0.1);
  // One-component ripple: rings inside the disc that three components remove.
  EXPECT_GT(circ1.ripple, 1.5 * circ3.ripple);
  // The Gaussian has no disc at all: a soft blob.
  EXPECT_GT(gauss.edge_error, 1.3 * circ3.edge_error);
  EXPECT_LT(gauss.iou, circ3.iou - 0.2);
}

// A bright foreground square at 1 m, far out of focus, before a sharp striped wall at 4 m.
// The truth spreads the square over the wall around it; the seed's composite keeps in-focus
// pixels sharp, so the square keeps a hard edge. The near-edge band must show that, and
// score a near layer scattered over the background (the usual fix, done here in the test)
// clearly better.
// A flat aperture (tests/aperture_shape.h) of radius r on a dark ground, 4x4 subsamples a pixel.
postfx::RgbImage flat_aperture(int size, float r, int blades, float right_half_gain = 1.0f) {
  postfx::RgbImage img(size, size);
  const float c = 0.5f * size;
  const base::Aperture aperture{blades, 0.0f, 1.0f};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int in = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx)
          in += testutil::inside_disc(aperture, (x + (sx + 0.5) / 4 - c) / r,
                                      (y + (sy + 0.5) / 4 - c) / r, false);
      const float v = 0.01f + 10.0f * in / 16.0f * (x >= c ? right_half_gain : 1.0f);
      for (int ch = 0; ch < 3; ++ch) img.c[ch].at(x, y) = v;
    }
  return img;
}

// Asymmetry is measured against the truth's sectors: a perfect pentagon is not lopsided for its
// own shape (its 8 sectors alone spread by 0.054, over the 0.05), a dimmed side is.
TEST(Metrics, AsymmetryIsAgainstTheTruthsOwnSectors) {
  constexpr int kSize = 128;
  const eval::Highlight light{kSize / 2.0f, kSize / 2.0f, 48.0f};
  const postfx::RgbImage pentagon = flat_aperture(kSize, 24.0f, 5);
  const postfx::RgbImage circle = flat_aperture(kSize, 24.0f, 0);
  const std::vector<double> truth_sectors = eval::sector_means(pentagon.view(), light);
  EXPECT_LT(eval::bokeh_shape(circle.view(), light).asymmetry, 0.01);
  EXPECT_GT(eval::bokeh_shape(pentagon.view(), light).asymmetry, 0.04);
  EXPECT_LT(eval::bokeh_shape(pentagon.view(), light, {}, truth_sectors).asymmetry, 1e-9);
  const postfx::RgbImage lopsided = flat_aperture(kSize, 24.0f, 5, 0.85f);
  EXPECT_GT(eval::bokeh_shape(lopsided.view(), light, {}, truth_sectors).asymmetry, 0.05);
}

TEST(Metrics, NearEdgeBandCatchesHardNearEdges) {
  constexpr int kW = 192, kH = 128;
  const Lens lens{100.0f, 2.0f, 4.0f};  // the square's CoC about -20 px
  engine::Scene scene;
  scene.materials = {emissive(glm::vec3(0.05f)), emissive(glm::vec3(0.8f)),
                     emissive(glm::vec3(1.5f, 0.4f, 0.1f))};
  scene.meshes.push_back(quad_at({-3, -3}, {3, 3}, -4.0f, 0));
  for (int i = -12; i <= 12; ++i)
    scene.meshes.push_back(quad_at({0.1f * i, -3.0f}, {0.1f * i + 0.05f, 3.0f}, -3.99f, 1));
  scene.meshes.push_back(quad_at({-0.05f, -0.05f}, {0.05f, 0.05f}, -1.0f, 2));
  const auto [sharp, truth] = render_sharp_and_truth(scene, kW, kH, lens, 256);
  postfx::Plane coc;
  const postfx::RgbImage seed = apply_dof(sharp, lens, "circular", {{"components", 2}}, &coc);
  const eval::Mask band = eval::near_edge_band(sharp.depth_view(), coc.view());
  ASSERT_GT(band.count(), 300u);
  // Nothing of the band lies on the square itself.
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (band.at(x, y)) {
        ASSERT_GT(sharp.depth_view().at(x, y), 3.0f);
      }

  // The near layer scattered as discs of its own CoC (as a gather), laid over the result.
  postfx::RgbImage fixed(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      glm::vec3 near(0.0f);
      float cover = 0.0f;
      if (coc.at(x, y) > -3.0f)
        for (int qy = std::max(0, y - 16); qy <= std::min(kH - 1, y + 16); ++qy)
          for (int qx = std::max(0, x - 16); qx <= std::min(kW - 1, x + 16); ++qx) {
            const float r = -0.5f * coc.at(qx, qy);
            if (r < 1.5f || float((qx - x) * (qx - x) + (qy - y) * (qy - y)) > r * r) continue;
            const float weight = 1.0f / (3.14159265f * r * r);
            cover += weight;
            for (int c = 0; c < 3; ++c) near[c] += weight * sharp.color().c[c].at(qx, qy);
          }
      cover = std::min(cover, 1.0f);
      for (int c = 0; c < 3; ++c)
        fixed.c[c].at(x, y) = near[c] + (1.0f - cover) * seed.c[c].at(x, y);
    }
  const eval::Mask all = eval::everything(kW, kH);
  const double band_seed = eval::psnr_srgb(seed.view(), truth.color(), band);
  const double band_fixed = eval::psnr_srgb(fixed.view(), truth.color(), band);
  const double all_seed = eval::psnr_srgb(seed.view(), truth.color(), all);
  const double all_fixed = eval::psnr_srgb(fixed.view(), truth.color(), all);
  RecordProperty("near_band_psnr_seed", std::to_string(band_seed));
  RecordProperty("near_band_psnr_near_layer", std::to_string(band_fixed));
  std::printf("near-edge band: seed %.2f dB, near layer %.2f dB; whole image %.2f / %.2f dB\n",
              band_seed, band_fixed, all_seed, all_fixed);
  EXPECT_GT(band_fixed, band_seed + 2.0);
  // The band isolates the failure: it moves the band's score more than the whole image's.
  EXPECT_GT(band_fixed - band_seed, all_fixed - all_seed);
}

// Fine bright stripes slightly out of focus while the camera pans a quarter pixel a frame: the
// quarter-res pipeline aliases them, so its output flickers more than the truth, and more than
// a full-resolution disc blur of the same frames. The input frames are anti-aliased (256
// jittered pinhole renders), or the renderer's own stair-stepping would swamp both.
TEST(Metrics, FlickerCatchesQuarterResShimmer) {
  constexpr int kW = 192, kH = 128, kFrames = 6;
  const Lens lens{100.0f, 2.0f, 3.0f};  // the stripes' CoC about 4.6 px
  engine::Scene scene;
  scene.materials = {emissive(glm::vec3(0.02f)), emissive(glm::vec3(2.0f))};
  scene.meshes.push_back(quad_at({-6, -6}, {6, 6}, -6.01f, 0));
  for (int i = -26; i <= 26; ++i)  // a period of 2.3 px, near the quarter-res Nyquist limit
    scene.meshes.push_back(quad_at({0.026f * i, -0.5f}, {0.026f * i + 0.013f, 0.5f}, -6.0f, 1));
  engine::Renderer renderer(scene, 2);
  engine::RenderSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.shading = engine::Shading::Unlit;
  const float metres_per_px_at_6m = 6.0f * 36.0f / lens.f_mm / kW;
  std::vector<engine::Frame> truth(kFrames);
  std::vector<postfx::RgbImage> quarter, full;
  for (int t = 0; t < kFrames; ++t) {
    engine::Camera camera = pinhole(kW, kH, lens.f_mm);
    camera.position.x = 0.25f * t * metres_per_px_at_6m;
    engine::Frame sharp;
    engine::render_thin_lens(renderer, camera, settings,
                             {base::ThinLens::pinhole(lens.f_mm, lens.focus_m), 256}, sharp);
    engine::render_thin_lens(renderer, camera, settings,
                             {{lens.f_mm, lens.f_number, lens.focus_m}, 1024}, truth[t]);
    postfx::Plane coc;
    quarter.push_back(apply_dof(sharp, lens, "circular", {{"components", 2}}, &coc));
    postfx::RgbImage disc(kW, kH);  // full-res gather of each pixel's own CoC disc
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        // Each texel weighs the share of it inside the disc (a one-pixel ramp at the edge), so
        // the kernel does not jump as the radius crosses a texel.
        const float r = std::max(0.5f * std::abs(coc.at(x, y)), 0.5f);
        glm::vec3 sum(0.0f);
        float n = 0;
        const int ir = static_cast<int>(std::ceil(r + 0.5f));
        for (int dy = -ir; dy <= ir; ++dy)
          for (int dx = -ir; dx <= ir; ++dx) {
            const float w =
                std::clamp(r - std::sqrt(static_cast<float>(dx * dx + dy * dy)) + 0.5f, 0.0f, 1.0f);
            const int qx = std::clamp(x + dx, 0, kW - 1), qy = std::clamp(y + dy, 0, kH - 1);
            for (int c = 0; c < 3; ++c) sum[c] += w * sharp.color().c[c].at(qx, qy);
            n += w;
          }
        for (int c = 0; c < 3; ++c) disc.c[c].at(x, y) = sum[c] / n;
      }
    full.push_back(std::move(disc));
  }
  std::vector<postfx::ConstRgbView> t_views, q_views, f_views;
  for (int t = 0; t < kFrames; ++t) {
    t_views.push_back(truth[t].color());
    q_views.push_back(quarter[t].view());
    f_views.push_back(full[t].view());
  }
  const double quarter_flicker = eval::flicker(q_views, t_views);
  const double full_flicker = eval::flicker(f_views, t_views);
  RecordProperty("flicker_quarter_res", std::to_string(quarter_flicker));
  RecordProperty("flicker_full_res_disc", std::to_string(full_flicker));
  std::printf("flicker (1/255): quarter-res circular %.3f, full-res disc %.3f\n", quarter_flicker,
              full_flicker);
  EXPECT_EQ(eval::flicker(t_views, t_views), 0.0);
  EXPECT_GT(quarter_flicker, 1.5 * full_flicker);
}

// dof eval's rows come from the registry: every preset of every method, in its order.
TEST(Metrics, EvalPresetsAreTheRegistrysPresets) {
  const std::vector<eval::EvalPreset> presets = eval::eval_presets();
  std::size_t n = 0;
  for (const postfx::MethodInfo* m : postfx::methods()) n += m->presets.size();
  ASSERT_EQ(presets.size(), n);
  EXPECT_EQ(presets.front().name, postfx::methods().front()->presets.front().name);
  for (const eval::EvalPreset& p : presets) {
    EXPECT_EQ(p.settings.method, p.method->name);
    EXPECT_EQ(postfx::methods()[p.method_index], p.method);
  }
  // The gallery's crops: each method's medium tier, and the preset that turns a switch off.
  EXPECT_EQ(eval::crop_presets(presets),
            (std::vector<std::string>{"poisson32", "poisson32-no-halo-fix", "gaussian13",
                                      "circular2", "layered4"}));
}

// One field table writes the CSV and the JSON: a pass one row lacks is an empty cell and no
// key, an unmeasured score an empty cell and null, and grouped fields one JSON object.
TEST(Metrics, FieldTableWritesCsvAndJsonAlike) {
  eval::Row a, b;
  a.shot = b.shot = "t";
  a.scene = b.scene = "s";
  a.preset = "a1";
  a.method = "a";
  a.passes.passes = {{"coc", 1.0}, {"blur x", 2.0}, {"composite", 3.0}};
  a.ms = 6.0;
  a.bokeh_iou = 0.5;
  b.preset = "b1";
  b.method = "b";
  b.passes.passes = {{"coc", 1.5}, {"gather", 4.0}, {"composite", 3.5}};
  b.ms = 9.0;
  b.working_bytes = 42;
  const std::vector<eval::Row> rows = {a, b};
  const std::vector<eval::Field> table = eval::fields(rows);
  std::ostringstream csv, json;
  eval::write_csv(csv, table, rows);
  eval::write_json(json, {{"width", eval::Value(std::size_t{64})}}, table, rows);
  const std::string c = csv.str(), j = json.str();
  // gather, which only b has, goes before composite, which both have.
  EXPECT_EQ(c.find("shot,scene,preset,method,ms,coc_ms,blur_x_ms,gather_ms,composite_ms,"
                   "working_bytes,halo_band_pixels,near_edge_band_pixels,highlights,"
                   "flicker_moving_pixels,psnr_linear_db,"),
            0u)
      << c;
  EXPECT_NE(c.find("\nt,s,a1,a,6.0000,1.0000,2.0000,,3.0000,0,0,0,0,0,,"), std::string::npos) << c;
  EXPECT_NE(c.find("\nt,s,b1,b,9.0000,1.5000,,4.0000,3.5000,42,0,0,0,0,,"), std::string::npos) << c;
  EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), 3);
  EXPECT_EQ(j.find("{\"width\": 64, \"rows\": [\n"), 0u) << j;
  EXPECT_NE(j.find("\"passes_ms\": {\"coc\": 1.000000, \"blur_x\": 2.000000, \"composite\": "
                   "3.000000}, \"working_bytes\": 0, \"counts\": {\"halo_band_pixels\": 0, "
                   "\"near_edge_band_pixels\": 0, \"highlights\": 0, \"flicker_moving_pixels\": "
                   "0}, \"psnr_linear_db\": null"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"passes_ms\": {\"coc\": 1.500000, \"gather\": 4.000000, \"composite\": "
                   "3.500000}"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"bokeh\": {\"iou\": 0.500000, \"asymmetry\": null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"psnr_srgb_2k_db\": null}\n]}\n"), std::string::npos) << j;
}

}  // namespace
