// Small helpers shared by the postfx tests: deterministic random images and image statistics.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>

#include "postfx/dof.h"
#include "postfx/image.h"

namespace testutil {

inline postfx::RgbImage random_color(int w, int h, std::uint32_t seed, float lo = 0.0f,
                                     float hi = 4.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  postfx::RgbImage img(w, h);
  for (auto& p : img.c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) p.at(x, y) = u(rng);
  return img;
}

// The chain's passes one by one (DepthOfField::run_pass), which keep its intermediates:
// apply() of a method that streams keeps no quarter-res image.
inline void run_passes(postfx::DepthOfField& dof, const postfx::ConstRgbView& color,
                       postfx::ConstImageView depth, const postfx::RgbView& out) {
  dof.prepare(color.width(), color.height());
  const postfx::DepthOfField::FrameIo io{color, depth, out};
  for (std::size_t i = 0; i < dof.pass_names().size(); ++i) dof.run_pass(i, io);
}

inline postfx::Plane constant_plane(int w, int h, float v) {
  postfx::Plane p(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) p.at(x, y) = v;
  return p;
}

inline double mean(postfx::ConstImageView v) {
  double s = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) s += v.at(x, y);
  return s / (static_cast<double>(v.width) * v.height);
}

inline double max_abs_diff(postfx::ConstImageView a, postfx::ConstImageView b) {
  double m = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const double d = std::abs(static_cast<double>(a.at(x, y)) - b.at(x, y));
      if (!(d <= m)) m = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
    }
  return m;
}

}  // namespace testutil
