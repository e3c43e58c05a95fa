#include "postfx/kernels.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "glsl.h"

namespace postfx {
namespace {

struct CsvRow {
  int components, index;
  float a, b, A, B;
};
// Generated at configure time from postfx/data/circular_kernels.csv.
constexpr CsvRow kCsvRows[] = {
#include "circular_kernels_data.inc"
};

}  // namespace

const std::vector<CircularComponentCoeffs>& circular_coefficients(int components) {
  static const std::vector<std::vector<CircularComponentCoeffs>> sets = [] {
    std::vector<std::vector<CircularComponentCoeffs>> s(7);
    for (const CsvRow& r : kCsvRows) s.at(r.components).push_back({r.a, r.b, r.A, r.B});
    return s;
  }();
  if (components < 1 || components > 6 || static_cast<int>(sets[components].size()) != components)
    throw std::invalid_argument("circular kernel: components must be 1..6");
  return sets[components];
}

CircularKernel make_circular_kernel(int components, int radius) {
  if (radius < 1 || radius > 64)
    throw std::invalid_argument("circular kernel: radius must be 1..64");
  CircularKernel k;
  k.components = components;
  k.radius = radius;
  k.coeffs = circular_coefficients(components);
  const int taps = 2 * radius + 1;
  std::vector<std::vector<std::complex<double>>> raw(components);
  for (int c = 0; c < components; ++c) {
    for (int i = -radius; i <= radius; ++i) {
      glm::vec2 z =
          glsl::circularComponent(static_cast<float>(i) / radius, k.coeffs[c].a, k.coeffs[c].b);
      raw[c].emplace_back(z.x, z.y);
    }
  }
  // Garcia: S = sum over components and tap pairs of A Re(k(x)k(y)) + B Im(k(x)k(y)).
  double s = 0;
  for (int c = 0; c < components; ++c) {
    std::complex<double> sum1 = 0;
    for (auto z : raw[c]) sum1 += z;
    std::complex<double> sum2 = sum1 * sum1;  // sum over pairs of k(x)k(y)
    s += k.coeffs[c].A * sum2.real() + k.coeffs[c].B * sum2.imag();
  }
  k.normalisation = s;
  const double scale = 1.0 / std::sqrt(s);
  k.weights.resize(components);
  k.y_weight_re.resize(components);
  k.y_weight_im.resize(components);
  for (int c = 0; c < components; ++c) {
    for (int i = 0; i < taps; ++i) {
      std::complex<float> w(static_cast<float>(raw[c][i].real() * scale),
                            static_cast<float>(raw[c][i].imag() * scale));
      k.weights[c].push_back(w);
      glm::vec2 yw =
          glsl::circularYWeights(glm::vec2(w.real(), w.imag()), k.coeffs[c].A, k.coeffs[c].B);
      k.y_weight_re[c].push_back(yw.x);
      k.y_weight_im[c].push_back(yw.y);
    }
  }
  return k;
}

std::vector<double> circular_kernel_2d(const CircularKernel& k) {
  const int taps = 2 * k.radius + 1;
  std::vector<double> out(static_cast<std::size_t>(taps) * taps, 0.0);
  for (int c = 0; c < k.components; ++c)
    for (int y = 0; y < taps; ++y)
      for (int x = 0; x < taps; ++x) {
        std::complex<double> p =
            std::complex<double>(k.weights[c][x]) * std::complex<double>(k.weights[c][y]);
        out[y * taps + x] += k.coeffs[c].A * p.real() + k.coeffs[c].B * p.imag();
      }
  return out;
}

KernelQuality measure_circular_quality(int components) {
  const auto& co = circular_coefficients(components);
  constexpr int n = 401;
  std::vector<double> value(n * n);
  auto coord = [](int i) { return -1.0 + 2.0 * i / (n - 1); };
  for (int yi = 0; yi < n; ++yi)
    for (int xi = 0; xi < n; ++xi) {
      double r2 = coord(xi) * coord(xi) + coord(yi) * coord(yi);
      double v = 0;
      for (const auto& c : co) {
        std::complex<double> z = std::exp(std::complex<double>(-c.a, c.b) * r2);
        v += c.A * z.real() + c.B * z.imag();
      }
      value[yi * n + xi] = v;
    }
  double sum = 0, sum2 = 0;
  int count = 0;
  for (int yi = 0; yi < n; ++yi)
    for (int xi = 0; xi < n; ++xi) {
      double r2 = coord(xi) * coord(xi) + coord(yi) * coord(yi);
      if (r2 < 0.64) {
        sum += value[yi * n + xi];
        sum2 += value[yi * n + xi] * value[yi * n + xi];
        ++count;
      }
    }
  const double mean = sum / count;
  KernelQuality q;
  q.ripple = std::sqrt(std::max(0.0, sum2 / count - mean * mean)) / std::abs(mean);
  double err = 0, disc = 0;
  for (int yi = 0; yi < n; ++yi)
    for (int xi = 0; xi < n; ++xi) {
      double r2 = coord(xi) * coord(xi) + coord(yi) * coord(yi);
      double d = r2 <= 1.0 ? 1.0 : 0.0;
      err += std::abs(value[yi * n + xi] / mean - d);
      disc += d;
    }
  q.disc_error = err / disc;
  return q;
}

std::vector<float> gaussian_weights(int taps, float sigma) {
  if (taps < 3 || taps % 2 == 0) throw std::invalid_argument("gaussian: taps must be odd and >= 3");
  const int half = (taps - 1) / 2;
  std::vector<double> w(taps);
  double sum = 0;
  for (int i = -half; i <= half; ++i) {
    w[i + half] = glsl::gaussianWeight(static_cast<float>(i) / half, sigma);
    sum += w[i + half];
  }
  std::vector<float> out(taps);
  for (int i = 0; i < taps; ++i) out[i] = static_cast<float>(w[i] / sum);
  return out;
}

PoissonDisc make_poisson_disc(int count) {
  if (count < 1 || count > 256) throw std::invalid_argument("poisson: point count must be 1..256");
  // SplitMix64: a fixed seed gives the same points on every machine.
  std::uint64_t state = 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(count);
  auto next01 = [&state] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  };
  // Start from 0.85 of the hexagonal-packing spacing for `count` points in the unit disc and
  // shrink when darts keep missing.
  double min_dist = 0.85 * std::sqrt(2.0 * M_PI / (std::sqrt(3.0) * count));
  PoissonDisc disc;
  int misses = 0;
  while (static_cast<int>(disc.points.size()) < count) {
    double r = std::sqrt(next01()), phi = 2.0 * M_PI * next01();
    double x = r * std::cos(phi), y = r * std::sin(phi);
    bool ok = true;
    for (const Point2& p : disc.points)
      if ((p.x - x) * (p.x - x) + (p.y - y) * (p.y - y) < min_dist * min_dist) {
        ok = false;
        break;
      }
    if (ok) {
      disc.points.push_back({static_cast<float>(x), static_cast<float>(y)});
      misses = 0;
    } else if (++misses > 2000) {
      min_dist *= 0.97;
      misses = 0;
    }
  }
  disc.min_distance = static_cast<float>(min_dist);
  return disc;
}

}  // namespace postfx
