// EXR in and out through OpenImageIO for the examples: one channel into a postfx plane (rows
// padded as postfx keeps them), and linear RGB planes out as a float EXR.
#pragma once

#include <OpenImageIO/imageio.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "postfx/image.h"

// Reads channel `name` of the open file straight into a plane, at the plane's stride.
inline postfx::Plane read_channel(OIIO::ImageInput& in, const std::string& name) {
  const OIIO::ImageSpec& spec = in.spec();
  const int ch = spec.channelindex(name);
  if (ch < 0) {
    std::string names;
    for (const std::string& n : spec.channelnames) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error("no channel " + name + " among " + names);
  }
  postfx::Plane plane(spec.width, spec.height);
  if (!in.read_image(0, 0, ch, ch + 1, OIIO::TypeDesc::FLOAT, plane.row(0), sizeof(float),
                     plane.stride() * static_cast<OIIO::stride_t>(sizeof(float))))
    throw std::runtime_error(in.geterror());
  return plane;
}

inline void write_rgb_exr(const std::string& path, const postfx::ConstRgbView& rgb) {
  const int w = rgb.width(), h = rgb.height();
  std::vector<float> pixels(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        pixels[(static_cast<std::size_t>(y) * w + x) * 3 + c] = rgb.c[c].at(x, y);
  auto out = OIIO::ImageOutput::create(path);
  const OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) ||
      !out->close())
    throw std::runtime_error("cannot write " + path + ": " +
                             (out ? out->geterror() : OIIO::geterror()));
}
