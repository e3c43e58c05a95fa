// The evaluation metrics: PSNR and SSIM on known cases, and the halo band, which must
// score the seed's failure mode: a sharp subject bleeding onto the blurred background
// behind it is worse for the Gaussian (no depth-aware weights) than for the Poisson gather
// with the seed's weights, measured against the thin-lens ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/renderer.h"
#include "engine/thin_lens.h"
#include "metrics.h"
#include "postfx/dof.h"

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
  engine::ThinLensSettings lens{f_mm, 1.4f, 2.0f, 256};
  engine::render_thin_lens(renderer, camera, settings, lens, truth);

  const auto view = [](const engine::Frame& f) {
    return postfx::ConstRgbView(std::array<postfx::ConstImageView, 3>{
        postfx::ConstImageView(f.plane(0), f.width(), f.height(), f.stride()),
        postfx::ConstImageView(f.plane(1), f.width(), f.height(), f.stride()),
        postfx::ConstImageView(f.plane(2), f.width(), f.height(), f.stride())});
  };
  const postfx::ConstImageView depth(sharp.depth(), kW, kH, sharp.stride());
  const auto run = [&](postfx::Method method, bool depth_aware, eval::Mask* band) {
    postfx::DofSettings s;
    s.coc.lens = {f_mm, 1.4f, 2.0f, sensor};
    s.method = method;
    s.poisson_depth_aware = depth_aware;
    s.threads = 1;
    postfx::DepthOfField dof(s);
    postfx::RgbImage out(kW, kH);
    dof.apply(view(sharp), depth, out.view());
    if (band) *band = eval::halo_band(depth, dof.coc(), 8);
    return eval::psnr_linear(out.view(), view(truth), *band);
  };
  eval::Mask band;
  const double poisson = run(postfx::Method::Poisson, true, &band);
  ASSERT_GT(band.count(), 500u);  // the band exists: background around the square
  const double poisson_plain = run(postfx::Method::Poisson, false, &band);
  const double gaussian = run(postfx::Method::Gaussian, false, &band);
  RecordProperty("halo_band_psnr_poisson_depth_aware", std::to_string(poisson));
  RecordProperty("halo_band_psnr_poisson_plain", std::to_string(poisson_plain));
  RecordProperty("halo_band_psnr_gaussian", std::to_string(gaussian));
  EXPECT_GT(poisson, gaussian + 1.0);
  EXPECT_GT(poisson, poisson_plain);
}

}  // namespace
