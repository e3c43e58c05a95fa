// The sRGB transfer curve (IEC 61966-2-1), both ways, on [0, 1]: its one C++ home (the GL
// path's shaders decode through GL's sRGB formats). T is the precision the arithmetic runs in;
// each caller keeps the one it had, so every decoded texel and encoded pixel stays bit for bit.
#pragma once

#include <cmath>
#include <concepts>

namespace base {

template <std::floating_point T>
T srgb_to_linear(T encoded) {
  return encoded <= T(0.04045) ? encoded / T(12.92)
                               : std::pow((encoded + T(0.055)) / T(1.055), T(2.4));
}

template <std::floating_point T>
T linear_to_srgb(T linear) {
  return linear <= T(0.0031308) ? linear * T(12.92)
                                : T(1.055) * std::pow(linear, T(1) / T(2.4)) - T(0.055);
}

}  // namespace base
