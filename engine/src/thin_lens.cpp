#include "engine/thin_lens.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

namespace engine {
namespace {

// The sample order: a 2D Sobol sequence (its first two dimensions, a (0,2)-sequence in base
// 2), Owen-scrambled by hashing. Any aligned run of 2^m indices of it, the first 2^m above
// all, is a (0,m,2)-net: every box [a/2^i, (a+1)/2^i) x [b/2^j, (b+1)/2^j) with i + j = m
// holds exactly one point. So each power-of-2 prefix is stratified as finely as its count
// allows, in columns, rows and every shape between, and a truth converges as samples are
// added instead of sweeping the aperture row by row.

std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// A bijection of 32-bit words in which each bit is flipped by a function of the seed and of
// the bits MORE significant than it only (done on the reversed word, where additions,
// multiplications and x ^= x * even carry only upwards). Read as a binary fraction that is an
// Owen scramble: nets stay nets. Read as an index it maps every aligned block of 2^m indices
// onto another aligned block of 2^m, shuffling within.
std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x2C1B3C6Cu;
  x *= (seed >> 8) | 1u;
  x ^= x * 0x9F3A5D2Eu;
  x += (seed ^ 0x68E31DA4u) * 0x85EBCA6Au;  // even: leaves the first digit's flip to seed
  x ^= x * 0xE54D7A92u;
  return reverse_bits(x);
}

// The Sobol sequence's second dimension (its first is reverse_bits(i)): each direction
// number is the one before xor itself shifted right by one.
std::uint32_t sobol_second(std::uint32_t i) {
  std::uint32_t r = 0;
  for (std::uint32_t v = 0x80000000u; i != 0; i >>= 1, v ^= v >> 1)
    if (i & 1u) r ^= v;
  return r;
}

float unit_float(std::uint32_t x) {
  return static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
}

// Point `i` of the scrambled sequence `seed`: the index shuffled first (an aligned block to
// another, so prefixes stay nets), then each coordinate scrambled on its own.
glm::vec2 progressive_point(std::uint32_t i, std::uint32_t seed) {
  const std::uint32_t j = owen_scramble(i, seed * 0x27D4EB2Fu + 0x165667B1u);
  return glm::vec2(unit_float(owen_scramble(reverse_bits(j), seed ^ 0xA511E9B3u)),
                   unit_float(owen_scramble(sobol_second(j), seed ^ 0x63D83595u)));
}

// The seeds of the lens's and the jitter's sequences: two sequences, so that a lens sample's
// jitter does not follow from its place on the aperture.
constexpr std::uint32_t kLensSeed = 0x5EEDu, kJitterSeed = 0xB0CE4u;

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
  const int count = std::max(1, settings.samples);
  const float f = lens.focal_length_mm * 1e-3f;
  // In float, as the ground truth has always been computed; a pinhole's aperture is 0 exactly.
  const float aperture_radius = lens.is_pinhole() ? 0.0f : 0.5f * f / lens.f_number;
  std::vector<LensSample> samples;
  samples.reserve(static_cast<std::size_t>(count));
  const std::uint32_t variant = settings.sequence * 0x9E3779B9u;  // 0 for the truth's own
  for (int k = 0; k < count; ++k) {
    const auto i = static_cast<std::uint32_t>(k);
    LensSample s;
    s.aperture_uv = progressive_point(i, kLensSeed ^ variant);
    s.offset = aperture_radius * aperture_point(lens.aperture, s.aperture_uv.x, s.aperture_uv.y);
    s.jitter = progressive_point(i, kJitterSeed ^ (variant * 3u)) - glm::vec2(0.5f);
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
  const int total = static_cast<int>(samples.size());
  const int workers = std::clamp(renderer.threads(), 1, total);
  const std::ptrdiff_t stride = frame.stride();
  const std::size_t n = static_cast<std::size_t>(stride) * frame.height();
  std::vector<double> sum[3];
  for (auto& plane : sum) plane.assign(n, 0.0);

  // Round by round: worker w renders sample round * workers + w on its own renderer, then each
  // worker adds that round's frames, in sample order, into its own band of rows. Every pixel's
  // sum so runs over the samples in order, as one thread would take it.
  std::vector<std::unique_ptr<Renderer>> own;  // one thread each; none when serial
  if (workers > 1)
    for (int w = 0; w < workers; ++w)
      own.push_back(std::make_unique<Renderer>(renderer.scene(), 1));
  std::vector<Frame> frames(static_cast<std::size_t>(workers));
  std::barrier sync(workers);
  // A failure (a render's, the progress callback's) stops every worker at the end of its
  // round; the flag is set before a barrier and read after it, so all stop at the same one.
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto fail = [&] {
    const std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    failed = true;
  };
  const auto work = [&](int w) {
    const int row0 = frame.height() * w / workers, row1 = frame.height() * (w + 1) / workers;
    const std::size_t first = static_cast<std::size_t>(row0 * stride);
    const std::size_t last = static_cast<std::size_t>(row1 * stride);
    RenderSettings ws = s;
    for (int base = 0; base < total; base += workers) {
      const int in_round = std::min(workers, total - base);
      if (w < in_round && !failed) {
        try {
          const LensSample& sample = samples[static_cast<std::size_t>(base + w)];
          ws.lens_offset = sample.offset;
          ws.jitter = sample.jitter;
          (workers > 1 ? *own[static_cast<std::size_t>(w)] : renderer)
              .render(camera, ws, frames[static_cast<std::size_t>(w)]);
        } catch (...) {
          fail();
        }
      }
      sync.arrive_and_wait();
      if (!failed) {
        for (int k = 0; k < in_round; ++k)
          for (int c = 0; c < 3; ++c) {
            const float* in = frames[static_cast<std::size_t>(k)].plane(c);
            double* acc = sum[c].data();
            for (std::size_t i = first; i < last; ++i) acc[i] += in[i];
          }
        if (w == 0 && progress) {
          try {
            progress(base + in_round, total);
          } catch (...) {
            fail();
          }
        }
      }
      sync.arrive_and_wait();
      if (failed) return;
    }
  };
  {
    std::vector<std::jthread> helpers;
    try {
      for (int w = 1; w < workers; ++w) helpers.emplace_back(work, w);
    } catch (...) {  // no thread: the missing workers leave the barrier, the others stop
      fail();
      for (int w = 1 + static_cast<int>(helpers.size()); w < workers; ++w) sync.arrive_and_drop();
    }
    work(0);
  }
  if (failure) std::rethrow_exception(failure);
  const double inv = 1.0 / total;
  for (int c = 0; c < 3; ++c) {
    float* out = frame.plane(c);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(sum[c][i] * inv);
  }
}

}  // namespace engine
