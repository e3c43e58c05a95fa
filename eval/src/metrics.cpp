#include "eval/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "base/srgb.h"

namespace eval {
namespace {

float srgb_encode(float v) {
  v = std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
  return base::linear_to_srgb(v);
}

double psnr_from(double sum_sq, std::size_t n, double peak) {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mse = sum_sq / static_cast<double>(n);
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

// Rec. 709 luma of the tone-mapped sRGB image, as a dense width * height array.
std::vector<double> luma(const postfx::ConstRgbView& img) {
  const int w = img.width(), h = img.height();
  std::vector<double> out(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out[static_cast<std::size_t>(y) * w + x] = 0.2126 * srgb_encode(img.c[0].at(x, y)) +
                                                 0.7152 * srgb_encode(img.c[1].at(x, y)) +
                                                 0.0722 * srgb_encode(img.c[2].at(x, y));
  return out;
}

}  // namespace

std::size_t Mask::count() const {
  return static_cast<std::size_t>(
      std::count_if(in.begin(), in.end(), [](std::uint8_t v) { return v != 0; }));
}

Mask everything(int width, int height) {
  return {width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 1)};
}

double psnr_linear(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
                   const Mask& region) {
  double sum_sq = 0, peak = 0;
  std::size_t n = 0;
  for (int y = 0; y < reference.height(); ++y)
    for (int x = 0; x < reference.width(); ++x) {
      if (!region.at(x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double r = reference.c[c].at(x, y), d = test.c[c].at(x, y) - r;
        sum_sq += d * d;
        peak = std::max(peak, r);
        ++n;
      }
    }
  return psnr_from(sum_sq, n, peak > 0 ? peak : 1.0);
}

double psnr_srgb(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
                 const Mask& region) {
  double sum_sq = 0;
  std::size_t n = 0;
  for (int y = 0; y < reference.height(); ++y)
    for (int x = 0; x < reference.width(); ++x) {
      if (!region.at(x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = srgb_encode(test.c[c].at(x, y)) - srgb_encode(reference.c[c].at(x, y));
        sum_sq += d * d;
        ++n;
      }
    }
  return psnr_from(sum_sq, n, 1.0);
}

namespace {

// The SSIM window's weights per axis: a Gaussian of sigma 1.5 over 11 taps, summing to 1.
constexpr int kSsimRadius = 5;
std::array<double, 2 * kSsimRadius + 1> ssim_weights() {
  std::array<double, 2 * kSsimRadius + 1> weights{};
  double total = 0;
  for (int i = -kSsimRadius; i <= kSsimRadius; ++i)
    total += weights[i + kSsimRadius] = std::exp(-i * i / (2 * 1.5 * 1.5));
  for (double& wt : weights) wt /= total;
  return weights;
}

// The window's weighted mean at every pixel, the border clamped: rows, then columns.
std::vector<double> windowed_mean(const std::vector<double>& in, int w, int h) {
  static const std::array<double, 2 * kSsimRadius + 1> weights = ssim_weights();
  std::vector<double> rows(in.size()), out(in.size());
  for (int y = 0; y < h; ++y) {
    const double* src = in.data() + static_cast<std::size_t>(y) * w;
    double* dst = rows.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      double sum = 0;
      for (int d = -kSsimRadius; d <= kSsimRadius; ++d)
        sum += weights[d + kSsimRadius] * src[std::clamp(x + d, 0, w - 1)];
      dst[x] = sum;
    }
  }
  for (int y = 0; y < h; ++y) {
    double* dst = out.data() + static_cast<std::size_t>(y) * w;
    for (int d = -kSsimRadius; d <= kSsimRadius; ++d) {
      const double wt = weights[d + kSsimRadius];
      const double* src = rows.data() + static_cast<std::size_t>(std::clamp(y + d, 0, h - 1)) * w;
      for (int x = 0; x < w; ++x) dst[x] += wt * src[x];
    }
  }
  return out;
}

std::vector<double> product(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] * b[i];
  return out;
}

}  // namespace

SsimReference::SsimReference(const postfx::ConstRgbView& reference)
    : width_(reference.width()), height_(reference.height()), luma_(luma(reference)) {
  mean_ = windowed_mean(luma_, width_, height_);
  square_mean_ = windowed_mean(product(luma_, luma_), width_, height_);
}

std::vector<double> SsimReference::map(const postfx::ConstRgbView& test) const {
  const std::vector<double> a = luma(test);
  const std::vector<double> ma = windowed_mean(a, width_, height_);
  const std::vector<double> saa = windowed_mean(product(a, a), width_, height_);
  std::vector<double> out = windowed_mean(product(a, luma_), width_, height_);  // E[ab]
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double m_a = ma[i], m_b = mean_[i];
    const double va = saa[i] - m_a * m_a, vb = square_mean_[i] - m_b * m_b;
    const double cov = out[i] - m_a * m_b;
    out[i] =
        ((2 * m_a * m_b + c1) * (2 * cov + c2)) / ((m_a * m_a + m_b * m_b + c1) * (va + vb + c2));
  }
  return out;
}

double mean_over(const std::vector<double>& map, const Mask& region) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < map.size(); ++i)
    if (region.in[i]) {
      sum += map[i];
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double ssim(const postfx::ConstRgbView& test, const postfx::ConstRgbView& reference,
            const Mask& region) {
  return mean_over(SsimReference(reference).map(test), region);
}

Mask halo_band(postfx::ConstImageView depth, postfx::ConstImageView coc, int radius, float gap) {
  const int w = depth.width, h = depth.height;
  Mask band{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!(std::abs(coc.at(x, y)) <= 1.0f)) continue;  // in focus
      const float d = depth.at(x, y);
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h || dx * dx + dy * dy > radius * radius)
            continue;
          if (depth.at(xx, yy) >= gap * d) band.in[static_cast<std::size_t>(yy) * w + xx] = 1;
        }
    }
  return band;
}

Mask near_edge_band(postfx::ConstImageView depth, postfx::ConstImageView coc, float min_coc,
                    float gap) {
  const int w = depth.width, h = depth.height;
  Mask band{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  const auto blurry_near = [&](int x, int y) { return coc.at(x, y) <= -min_coc; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!blurry_near(x, y)) continue;
      // Only the rim of the foreground spreads past it; its inside reaches no one new.
      bool rim = false;
      for (int k = 0; k < 4 && !rim; ++k) {
        const int xx = x + (k == 0) - (k == 1), yy = y + (k == 2) - (k == 3);
        rim = xx >= 0 && yy >= 0 && xx < w && yy < h && !blurry_near(xx, yy);
      }
      if (!rim) continue;
      const float d = depth.at(x, y), reach = 0.5f * -coc.at(x, y);
      const int r = static_cast<int>(std::ceil(reach));
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h ||
              static_cast<float>(dx * dx + dy * dy) > reach * reach)
            continue;
          if (std::abs(coc.at(xx, yy)) <= 1.0f && depth.at(xx, yy) >= gap * d)
            band.in[static_cast<std::size_t>(yy) * w + xx] = 1;
        }
    }
  return band;
}

namespace {

double luminance(const postfx::ConstRgbView& img, int x, int y) {
  return 0.2126 * img.c[0].at(x, y) + 0.7152 * img.c[1].at(x, y) + 0.0722 * img.c[2].at(x, y);
}

// Luminance above the local background (the median of the ring 1.3..1.5 radii out).
struct HighlightWindow {
  int x0, y0, x1, y1;
  double background;
};
HighlightWindow window_of(const postfx::ConstRgbView& img, const Highlight& h) {
  const float r = 0.5f * h.diameter_px;
  HighlightWindow win{std::max(0, static_cast<int>(std::floor(h.x - 1.5f * r))),
                      std::max(0, static_cast<int>(std::floor(h.y - 1.5f * r))),
                      std::min(img.width() - 1, static_cast<int>(std::ceil(h.x + 1.5f * r))),
                      std::min(img.height() - 1, static_cast<int>(std::ceil(h.y + 1.5f * r))), 0.0};
  std::vector<double> ring;
  for (int y = win.y0; y <= win.y1; ++y)
    for (int x = win.x0; x <= win.x1; ++x) {
      const float d = std::hypot(x + 0.5f - h.x, y + 0.5f - h.y) / r;
      if (d >= 1.3f && d <= 1.5f) ring.push_back(luminance(img, x, y));
    }
  if (!ring.empty()) {
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    win.background = ring[ring.size() / 2];
  }
  return win;
}

}  // namespace

std::vector<Highlight> find_highlights(const postfx::ConstRgbView& sharp,
                                       postfx::ConstImageView coc, float min_luminance,
                                       float min_diameter_px) {
  const int w = sharp.width(), h = sharp.height();
  std::vector<int> label(static_cast<std::size_t>(w) * h, -1);
  struct Blob {
    double sx = 0, sy = 0, s = 0, peak = 0;
    float coc = 0;
  };
  std::vector<Blob> blobs;
  std::vector<std::pair<int, int>> stack;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (label[i] >= 0 || !(luminance(sharp, x, y) > min_luminance)) continue;
      const int id = static_cast<int>(blobs.size());
      Blob blob;
      label[i] = id;
      stack.push_back({x, y});
      while (!stack.empty()) {  // flood fill, 8-connected
        const auto [px, py] = stack.back();
        stack.pop_back();
        const double l = luminance(sharp, px, py);
        blob.sx += l * (px + 0.5);
        blob.sy += l * (py + 0.5);
        blob.s += l;
        if (l > blob.peak) {
          blob.peak = l;
          blob.coc = coc.at(px, py);
        }
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = px + dx, qy = py + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const std::size_t j = static_cast<std::size_t>(qy) * w + qx;
            if (label[j] < 0 && luminance(sharp, qx, qy) > min_luminance) {
              label[j] = id;
              stack.push_back({qx, qy});
            }
          }
      }
      blobs.push_back(blob);
    }
  std::vector<Highlight> all;
  for (const Blob& b : blobs)
    all.push_back(
        {static_cast<float>(b.sx / b.s), static_cast<float>(b.sy / b.s), std::abs(b.coc)});
  std::vector<Highlight> isolated;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Highlight& a = all[i];
    const float r = 0.5f * a.diameter_px, margin = 1.5f * r;
    if (a.diameter_px < min_diameter_px || a.x - margin < 0 || a.y - margin < 0 ||
        a.x + margin > w || a.y + margin > h)
      continue;
    bool alone = true;
    for (std::size_t j = 0; j < all.size() && alone; ++j)
      if (j != i)
        alone = std::hypot(a.x - all[j].x, a.y - all[j].y) >
                1.5f * r + 0.5f * std::max(all[j].diameter_px, 2.0f);
    if (alone) isolated.push_back(a);
  }
  std::sort(isolated.begin(), isolated.end(), [](const Highlight& a, const Highlight& b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
  });
  return isolated;
}

std::vector<double> radial_profile(const postfx::ConstRgbView& image, const Highlight& h,
                                   int bins) {
  const HighlightWindow win = window_of(image, h);
  const float r = 0.5f * h.diameter_px;
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0), n(sum.size(), 0.0);
  double inner = 0, inner_n = 0;
  for (int y = win.y0; y <= win.y1; ++y)
    for (int x = win.x0; x <= win.x1; ++x) {
      const double d = std::hypot(x + 0.5f - h.x, y + 0.5f - h.y) / r;
      const double v = luminance(image, x, y) - win.background;
      if (d < 0.5) {
        inner += v;
        inner_n += 1;
      }
      const int bin = static_cast<int>(d / 1.5 * bins);
      if (bin < bins) {
        sum[static_cast<std::size_t>(bin)] += v;
        n[static_cast<std::size_t>(bin)] += 1;
      }
    }
  const double plateau = inner_n > 0 && inner > 0 ? inner / inner_n : 1.0;
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = n[i] > 0 ? sum[i] / n[i] / plateau : 0.0;
  return sum;
}

HighlightMatch match_highlight(const postfx::ConstRgbView& image, const postfx::ConstRgbView& truth,
                               const Highlight& h) {
  const HighlightWindow a = window_of(image, h), b = window_of(truth, h);
  const float r = 0.5f * h.diameter_px;
  auto inside = [&](int x, int y, double radii) {
    return std::hypot(x + 0.5f - h.x, y + 0.5f - h.y) <= radii * r;
  };
  double energy[2] = {0, 0}, plateau[2] = {0, 0}, plateau_n = 0;
  for (int y = a.y0; y <= a.y1; ++y)
    for (int x = a.x0; x <= a.x1; ++x) {
      const double va = luminance(image, x, y) - a.background;
      const double vb = luminance(truth, x, y) - b.background;
      if (inside(x, y, 1.3)) {
        energy[0] += va;
        energy[1] += vb;
      }
      if (inside(x, y, 0.5)) {
        plateau[0] += va;
        plateau[1] += vb;
        plateau_n += 1;
      }
    }
  double both = 0, either = 0;
  for (int y = a.y0; y <= a.y1; ++y)
    for (int x = a.x0; x <= a.x1; ++x) {
      const bool la = luminance(image, x, y) - a.background > 0.5 * plateau[0] / plateau_n;
      const bool lb = luminance(truth, x, y) - b.background > 0.5 * plateau[1] / plateau_n;
      both += la && lb;
      either += la || lb;
    }
  HighlightMatch m;
  m.energy_ratio = energy[1] > 0 ? energy[0] / energy[1] : 0.0;
  m.iou = either > 0 ? both / either : 0.0;
  return m;
}

std::vector<double> sector_means(const postfx::ConstRgbView& image, const Highlight& h) {
  const HighlightWindow win = window_of(image, h);
  const float r = 0.5f * h.diameter_px;
  std::vector<double> sectors(8, 0.0), pixels(8, 0.0);
  for (int y = win.y0; y <= win.y1; ++y)
    for (int x = win.x0; x <= win.x1; ++x) {
      const double dx = x + 0.5 - h.x, dy = y + 0.5 - h.y;
      if (std::hypot(dx, dy) > 1.2 * r) continue;
      // Mean per pixel: the sectors hold unequal pixel counts.
      const double turn = std::atan2(dy, dx) / (2.0 * 3.14159265358979) + 0.5;
      const auto k = static_cast<std::size_t>(std::min(7.0, std::floor(turn * 8.0)));
      sectors[k] += std::max(luminance(image, x, y) - win.background, 0.0);
      pixels[k] += 1;
    }
  for (std::size_t k = 0; k < 8; ++k) sectors[k] /= std::max(pixels[k], 1.0);
  return sectors;
}

BokehShape bokeh_shape(const postfx::ConstRgbView& image, const Highlight& h,
                       const std::vector<double>& reference_profile,
                       const std::vector<double>& reference_sectors) {
  const HighlightWindow win = window_of(image, h);
  const float r = 0.5f * h.diameter_px;
  double inner = 0, inner_n = 0;
  for (int y = win.y0; y <= win.y1; ++y)
    for (int x = win.x0; x <= win.x1; ++x)
      if (std::hypot(x + 0.5f - h.x, y + 0.5f - h.y) < 0.5f * r) {
        inner += luminance(image, x, y) - win.background;
        inner_n += 1;
      }
  const double plateau = inner_n > 0 ? inner / inner_n : 0.0;
  BokehShape shape;
  double both = 0, either = 0;
  for (int y = win.y0; y <= win.y1; ++y)
    for (int x = win.x0; x <= win.x1; ++x) {
      const double v = luminance(image, x, y) - win.background;
      const bool lit = plateau > 0 && v > 0.5 * plateau;
      const bool disc = std::hypot(x + 0.5f - h.x, y + 0.5f - h.y) <= r;
      both += lit && disc;
      either += lit || disc;
    }
  shape.iou = either > 0 ? both / either : 0.0;
  // Each sector against the reference's, scaled to the same total: a difference, not a ratio,
  // so a sector the truth leaves nearly dark (a disc cut by a bar) does not blow up.
  const std::vector<double> sectors = sector_means(image, h);
  std::vector<double> expected(sectors.size(), 1.0);
  if (reference_sectors.size() == sectors.size()) expected = reference_sectors;
  double total = 0, expected_total = 0;
  for (std::size_t k = 0; k < sectors.size(); ++k) {
    total += sectors[k];
    expected_total += expected[k];
  }
  const double scale = expected_total > 0 ? total / expected_total : 0.0;
  const double mean = total / 8.0;
  double var = 0;
  for (std::size_t k = 0; k < sectors.size(); ++k)
    var += (sectors[k] - scale * expected[k]) * (sectors[k] - scale * expected[k]) / 8.0;
  shape.asymmetry = mean > 0 ? std::sqrt(var) / mean : 1.0;
  constexpr int kBins = 24;
  const std::vector<double> profile = radial_profile(image, h, kBins);
  double ripple = 0, ripple_n = 0, edge = 0, edge_n = 0;
  for (int i = 0; i < kBins; ++i) {
    const double d = (i + 0.5) * 1.5 / kBins;  // the bin's middle, in radii
    if (d >= 0.1 && d <= 0.8) {
      ripple += (profile[i] - 1.0) * (profile[i] - 1.0);
      ripple_n += 1;
    }
    if (d >= 0.6 && d <= 1.4) {
      const double want =
          reference_profile.size() == profile.size() ? reference_profile[i] : (d < 1.0 ? 1.0 : 0.0);
      edge += (profile[i] - want) * (profile[i] - want);
      edge_n += 1;
    }
  }
  shape.ripple = std::sqrt(ripple / ripple_n);
  shape.edge_error = std::sqrt(edge / edge_n);
  return shape;
}

double flicker(const std::vector<postfx::ConstRgbView>& method,
               const std::vector<postfx::ConstRgbView>& truth) {
  if (method.size() != truth.size() || method.size() < 2)
    return std::numeric_limits<double>::quiet_NaN();
  double sum_sq = 0;
  std::size_t n = 0;
  for (std::size_t t = 0; t + 1 < method.size(); ++t) {
    const auto &m0 = method[t], &m1 = method[t + 1], &g0 = truth[t], &g1 = truth[t + 1];
    for (int y = 0; y < m0.height(); ++y)
      for (int x = 0; x < m0.width(); ++x)
        for (int c = 0; c < 3; ++c) {
          const double dm = srgb_encode(m1.c[c].at(x, y)) - srgb_encode(m0.c[c].at(x, y));
          const double dg = srgb_encode(g1.c[c].at(x, y)) - srgb_encode(g0.c[c].at(x, y));
          sum_sq += (dm - dg) * (dm - dg);
          ++n;
        }
  }
  return 255.0 * std::sqrt(sum_sq / static_cast<double>(n));
}

}  // namespace eval
