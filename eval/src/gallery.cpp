#include "gallery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "base/srgb.h"

namespace eval {
namespace {

namespace fs = std::filesystem;

// A square crop, scaled up by `zoom` (nearest), clamped at the image's edges.
struct Crop {
  int x0 = 0, y0 = 0, size = 0;
};
postfx::RgbImage crop(const postfx::ConstRgbView& img, const Crop& c, int zoom) {
  postfx::RgbImage out(c.size * zoom, c.size * zoom);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x)
      for (int ch = 0; ch < 3; ++ch)
        out.c[ch].at(x, y) = img.c[ch].at(std::clamp(c.x0 + x / zoom, 0, img.width() - 1),
                                          std::clamp(c.y0 + y / zoom, 0, img.height() - 1));
  return out;
}
// Side by side, a 4-pixel white gap between.
postfx::RgbImage strip(const std::vector<postfx::RgbImage>& parts) {
  int w = 0, h = 0;
  for (const auto& p : parts) {
    w += p.width() + 4;
    h = std::max(h, p.height());
  }
  postfx::RgbImage out(std::max(w - 4, 1), std::max(h, 1));
  for (auto& plane : out.c)
    for (int y = 0; y < out.height(); ++y)
      for (int x = 0; x < out.width(); ++x) plane.at(x, y) = 1.0f;
  int x0 = 0;
  for (const auto& p : parts) {
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x) out.c[ch].at(x0 + x, y) = p.c[ch].at(x, y);
    x0 += p.width() + 4;
  }
  return out;
}
// The crop of `size` pixels holding the most of the region (searched on a coarse grid).
Crop densest(const Mask& m, int size) {
  Crop best{0, 0, size};
  std::size_t best_count = 0;
  const int step = std::max(4, size / 4);
  for (int y0 = 0; y0 + size <= m.height; y0 += step)
    for (int x0 = 0; x0 + size <= m.width; x0 += step) {
      std::size_t n = 0;
      for (int y = y0; y < y0 + size; y += 2)
        for (int x = x0; x < x0 + size; x += 2) n += m.at(x, y);
      if (n > best_count) {
        best_count = n;
        best = {x0, y0, size};
      }
    }
  return best_count > 0 ? best : Crop{};
}

}  // namespace

postfx::RgbImage error_heat_map(const postfx::ConstRgbView& test,
                                const postfx::ConstRgbView& truth) {
  // In double, as the image writer's transfer runs, so the display colours come back exactly.
  const auto encode = [](float v) {
    return static_cast<float>(base::linear_to_srgb<double>(std::clamp(v, 0.0f, 1.0f)));
  };
  const auto decode = [](float v) { return static_cast<float>(base::srgb_to_linear<double>(v)); };
  postfx::RgbImage map(truth.width(), truth.height());
  constexpr std::array<std::array<float, 3>, 5> kRamp = {
      {{0, 0, 0}, {0.1f, 0.2f, 0.9f}, {0.9f, 0.1f, 0.1f}, {1.0f, 0.9f, 0.1f}, {1, 1, 1}}};
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      float e = 0;
      for (int c = 0; c < 3; ++c)
        e = std::max(e, std::abs(encode(test.c[c].at(x, y)) - encode(truth.c[c].at(x, y))));
      const float t = std::clamp(e / 0.25f, 0.0f, 1.0f) * 4.0f;
      const int i = std::min(3, static_cast<int>(t));
      const float f = t - static_cast<float>(i);
      for (int c = 0; c < 3; ++c)
        map.c[c].at(x, y) = decode(kRamp[i][c] + f * (kRamp[i + 1][c] - kRamp[i][c]));
    }
  return map;
}

SceneGallery::SceneGallery(const Services& services, const fs::path& out_dir,
                           const std::string& scene, std::vector<std::string> crop_presets,
                           const postfx::ConstRgbView& truth, const postfx::ConstRgbView& sharp)
    : services_(services),
      dir_(out_dir / "gallery" / scene),
      scene_(scene),
      crop_presets_(std::move(crop_presets)),
      truth_(truth) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create " + dir_.string() + ": " + ec.message());
  services_.write_png((dir_ / "truth.png").string(), truth);
  services_.write_png((dir_ / "sharp.png").string(), sharp);
}

void SceneGallery::add(const std::string& preset, postfx::RgbImage&& out) {
  services_.write_png((dir_ / (preset + ".png")).string(), out.view());
  services_.write_png((dir_ / (preset + "_error.png")).string(),
                      error_heat_map(out.view(), truth_).view());
  if (std::find(crop_presets_.begin(), crop_presets_.end(), preset) != crop_presets_.end())
    kept_.emplace(preset, std::move(out));
}

std::vector<std::pair<std::string, std::string>> SceneGallery::write_crops(
    const Mask& halo, const Mask& near, const std::vector<Highlight>& lights) const {
  std::vector<std::pair<std::string, std::string>> written;
  const auto add_crop = [&](const std::string& what, const std::string& file, Crop c) {
    if (c.size <= 0) return;
    const int zoom = std::max(1, 160 / c.size);
    std::vector<postfx::RgbImage> parts;
    parts.push_back(crop(truth_, c, zoom));
    for (const std::string& p : crop_presets_)
      if (kept_.count(p)) parts.push_back(crop(kept_.at(p).view(), c, zoom));
    services_.write_png((dir_ / file).string(), strip(parts).view());
    written.push_back({what, "gallery/" + scene_ + "/" + file});
  };
  const int size = std::max(16, std::min(truth_.width(), truth_.height()) / 6);
  add_crop("halo band", "crop_halo.png", densest(halo, size));
  add_crop("near edge", "crop_near.png", densest(near, size));
  if (!lights.empty()) {
    const Highlight& h = lights[lights.size() / 2];
    const int s = std::max(16, static_cast<int>(std::ceil(1.6f * h.diameter_px)));
    add_crop("bokeh", "crop_bokeh.png",
             {static_cast<int>(h.x) - s / 2, static_cast<int>(h.y) - s / 2, s});
  }
  return written;
}

}  // namespace eval
