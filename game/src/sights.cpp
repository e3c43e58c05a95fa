#include "game/sights.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace game {
namespace {

constexpr float kNone = std::numeric_limits<float>::infinity();

// A rectangle [x0, x1) x [y0, y1), or a disc of radius r about (x0, y0), in frame pixels (y
// down), at a depth, of a colour.
struct Shape {
  float x0, y0, x1, y1;
  float r = 0;  // > 0: a disc
  float depth;
  glm::vec3 colour;
};

// How much of the pixel [p, p + 1) the span [a0, a1) covers.
float overlap(float a0, float a1, int p) {
  const float pf = static_cast<float>(p);
  return std::clamp(std::min(a1, pf + 1) - std::max(a0, pf), 0.0f, 1.0f);
}

// The pixel's coverage: exact for a rectangle (its area over the pixel), the distance to the
// rim for a disc (a disc a few pixels wide needs nothing finer).
float coverage(const Shape& s, int x, int y) {
  if (s.r <= 0) return overlap(s.x0, s.x1, x) * overlap(s.y0, s.y1, y);
  const float dx = static_cast<float>(x) + 0.5f - s.x0, dy = static_cast<float>(y) + 0.5f - s.y0;
  return std::clamp(s.r + 0.5f - std::sqrt(dx * dx + dy * dy), 0.0f, 1.0f);
}

}  // namespace

void draw_sights(float blend, const SightsLook& look, const engine::Frame& frame,
                 SightsLayer& layer) {
  const int w = frame.width(), h = frame.height();
  layer.width = layer.height = 0;
  if (!(blend > 0) || w <= 0 || h <= 0) return;
  blend = std::min(blend, 1.0f);
  // Sizes in pixels of a 720-line frame; y grows down. The sights rise into view as the gun
  // comes up: lowered, they sit rise x height further down.
  const float u = static_cast<float>(h) / 720.0f;
  const float cx = 0.5f * static_cast<float>(w);
  const float cy = 0.5f * static_cast<float>(h) + (1 - blend) * look.rise * static_cast<float>(h);
  const float bottom = static_cast<float>(h) + 1;
  const float notch = 11 * u, rear_outer = 100 * u, rear_top = cy + 16 * u;
  // Nearest first: the composite below lays each shape under those before it.
  Shape shapes[] = {
      {cx - rear_outer, rear_top, cx - notch, bottom, 0, look.rear_m, look.metal},
      {cx + notch, rear_top, cx + rear_outer, bottom, 0, look.rear_m, look.metal},
      {cx, cy + 2.5f * u, 0, 0, 2.5f * u, look.front_m, look.dot},  // on the post's tip
      {cx - 3 * u, cy, cx + 3 * u, bottom, 0, look.front_m, look.metal},
      {cx - 16 * u, cy + 90 * u, cx + 16 * u, bottom, 0, look.front_m, look.metal},
  };
  std::stable_sort(std::begin(shapes), std::end(shapes),
                   [](const Shape& a, const Shape& b) { return a.depth < b.depth; });

  // The layer covers every shape's pixels within the frame.
  auto bounds = [&](const Shape& s, int& x0, int& y0, int& x1, int& y1) {
    const float l = s.r > 0 ? s.x0 - s.r - 1 : s.x0, r = s.r > 0 ? s.x0 + s.r + 1 : s.x1;
    const float t = s.r > 0 ? s.y0 - s.r - 1 : s.y0, b = s.r > 0 ? s.y0 + s.r + 1 : s.y1;
    x0 = std::clamp(static_cast<int>(std::floor(l)), 0, w);
    x1 = std::clamp(static_cast<int>(std::ceil(r)), 0, w);
    y0 = std::clamp(static_cast<int>(std::floor(t)), 0, h);
    y1 = std::clamp(static_cast<int>(std::ceil(b)), 0, h);
  };
  int lx0 = w, ly0 = h, lx1 = 0, ly1 = 0;
  for (const Shape& s : shapes) {
    int x0, y0, x1, y1;
    bounds(s, x0, y0, x1, y1);
    if (x0 >= x1 || y0 >= y1) continue;
    lx0 = std::min(lx0, x0);
    ly0 = std::min(ly0, y0);
    lx1 = std::max(lx1, x1);
    ly1 = std::max(ly1, y1);
  }
  if (lx0 >= lx1 || ly0 >= ly1) return;  // lowered below the frame
  layer.x0 = lx0;
  layer.y0 = ly0;
  layer.width = lx1 - lx0;
  layer.height = ly1 - ly0;
  const std::size_t n = static_cast<std::size_t>(layer.width) * layer.height;
  layer.rgba.assign(4 * n, 0.0f);
  layer.depth.assign(n, kNone);

  const float* scene_depth = frame.depth();
  for (const Shape& s : shapes) {
    int x0, y0, x1, y1;
    bounds(s, x0, y0, x1, y1);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const float cov = coverage(s, x, y);
        if (cov <= 0) continue;
        // The scene nearer than the sight hides it (not a number: the sight is drawn).
        if (scene_depth[y * frame.stride() + x] <= s.depth) continue;
        const std::size_t i = static_cast<std::size_t>(y - ly0) * layer.width + (x - lx0);
        float* px = &layer.rgba[4 * i];
        const float through = (1 - px[3]) * cov;  // what the nearer shapes leave of it
        for (int c = 0; c < 3; ++c) px[c] += through * s.colour[c];
        px[3] += through;
        // The depth of the nearest shape covering half the pixel: the DoF sees one surface
        // per pixel, and a sliver of a near shape over a far one is the far one's.
        if (cov >= 0.5f && layer.depth[i] == kNone) layer.depth[i] = s.depth;
      }
  }
}

void composite_sights(const SightsLayer& layer, engine::Frame& frame) {
  if (layer.empty()) return;
  const std::ptrdiff_t stride = frame.stride();
  for (int y = 0; y < layer.height; ++y) {
    const std::ptrdiff_t row = (layer.y0 + y) * stride + layer.x0;
    const float* src = &layer.rgba[static_cast<std::size_t>(y) * layer.width * 4];
    const float* d = &layer.depth[static_cast<std::size_t>(y) * layer.width];
    for (int x = 0; x < layer.width; ++x) {
      const float* px = src + 4 * x;
      if (px[3] <= 0) continue;
      for (int c = 0; c < 3; ++c) {
        float& v = frame.plane(c)[row + x];
        v = px[c] + (1 - px[3]) * v;
      }
      if (d[x] != kNone) frame.depth()[row + x] = d[x];
    }
  }
}

}  // namespace game
