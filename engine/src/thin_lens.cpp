#include "engine/thin_lens.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace engine {
namespace {

// SplitMix64: a fixed sequence, so the ground truth is the same on every run.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
};

// Shirley and Chiu's concentric map: the unit square onto the unit disc, keeping strata.
glm::vec2 concentric_disc(float u, float v) {
  const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
  if (a == 0.0f && b == 0.0f) return glm::vec2(0.0f);
  constexpr float kQuarterPi = 0.785398163f;
  if (std::abs(a) > std::abs(b)) {
    const float phi = kQuarterPi * (b / a);
    return a * glm::vec2(std::cos(phi), std::sin(phi));
  }
  const float phi = 2.0f * kQuarterPi - kQuarterPi * (a / b);
  return b * glm::vec2(std::cos(phi), std::sin(phi));
}

// The unit square onto a regular polygon of `corners` corners on the unit circle, turned by
// `rotation` (radians), as Cycles samples a bladed aperture: u picks one of the triangles
// between the centre and a side (and is reused within it), then a uniform point in that
// triangle. At rotation 0 triangle 0's side is vertical, facing +x.
glm::vec2 polygon_point(int corners, float rotation, float u, float v) {
  const float n = static_cast<float>(corners);
  const float corner = std::min(std::floor(u * n), n - 1.0f);
  const float su = std::sqrt(u * n - corner);
  const float a = 1.0f - su, b = v * su;  // barycentric weights of the side's two corners
  const float half = 3.14159265f / n;
  const glm::vec2 p((a + b) * std::cos(half), (a - b) * std::sin(half));
  const float turn = rotation + corner * 2.0f * half;
  const float c = std::cos(turn), s = std::sin(turn);
  return glm::vec2(c * p.x - s * p.y, s * p.x + c * p.y);
}

// A point of the unit aperture (its circle of radius 1) for a point of the unit square.
glm::vec2 aperture_point(const base::Aperture& aperture, float u, float v) {
  glm::vec2 p =
      aperture.blades >= 3
          ? polygon_point(aperture.blades, aperture.rotation_deg * (3.14159265f / 180.0f), u, v)
          : concentric_disc(u, v);
  p.x /= aperture.ratio;  // anamorphic: squeezed horizontally
  return p;
}

}  // namespace

std::vector<LensSample> thin_lens_samples(const ThinLensSettings& settings) {
  const base::ThinLens& lens = settings.lens;
  const int side =
      std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(settings.samples)))));
  const float f = lens.focal_length_mm * 1e-3f;
  // In float, as the ground truth has always been computed; a pinhole's aperture is 0 exactly.
  const float aperture_radius = lens.is_pinhole() ? 0.0f : 0.5f * f / lens.f_number;
  SplitMix64 rng{0x5EEDu};
  std::vector<LensSample> samples;
  samples.reserve(static_cast<std::size_t>(side) * side);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const float u = (static_cast<float>(i) + rng.uniform()) / static_cast<float>(side);
      const float v = (static_cast<float>(j) + rng.uniform()) / static_cast<float>(side);
      LensSample s;
      s.offset = aperture_radius * aperture_point(lens.aperture, u, v);
      s.jitter = glm::vec2(rng.uniform() - 0.5f, rng.uniform() - 0.5f);
      samples.push_back(s);
    }
  return samples;
}

void render_thin_lens(Renderer& renderer, const Camera& camera, const RenderSettings& settings,
                      const ThinLensSettings& lens, Frame& frame,
                      const std::function<void(int, int)>& progress) {
  const std::vector<LensSample> samples = thin_lens_samples(lens);
  RenderSettings s = settings;
  s.focus_distance = lens.lens.focus_m;
  // The pinhole render first: its depth is the frame's depth.
  s.lens_offset = glm::vec2(0.0f);
  s.jitter = glm::vec2(0.0f);
  renderer.render(camera, s, frame);
  const std::size_t n = static_cast<std::size_t>(frame.stride()) * frame.height();
  std::vector<double> sum[3];
  for (auto& plane : sum) plane.assign(n, 0.0);
  Frame sample_frame;
  const int total = static_cast<int>(samples.size());
  for (int k = 0; k < total; ++k) {
    s.lens_offset = samples[static_cast<std::size_t>(k)].offset;
    s.jitter = samples[static_cast<std::size_t>(k)].jitter;
    renderer.render(camera, s, sample_frame);
    for (int c = 0; c < 3; ++c) {
      const float* in = sample_frame.plane(c);
      double* acc = sum[c].data();
      for (std::size_t i = 0; i < n; ++i) acc[i] += in[i];
    }
    if (progress) progress(k + 1, total);
  }
  const double inv = 1.0 / total;
  for (int c = 0; c < 3; ++c) {
    float* out = frame.plane(c);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(sum[c][i] * inv);
  }
}

}  // namespace engine
