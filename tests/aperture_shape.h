// The aperture's shape for the tests, written independently of the code under test: a point
// is inside a regular polygon when it is inside every side's half-plane, the sides joining
// the corners at rotation + pi / N + 2 pi k / N on the unit circle (Blender Cycles' layout),
// squeezed horizontally by the ratio.
#pragma once

#include <cmath>

#include "base/lens.h"

namespace testutil {

// (x, y) in aperture coordinates (x right, y up), the aperture of radius 1.
inline bool inside_aperture(const base::Aperture& a, double x, double y) {
  x *= a.ratio;
  if (a.blades == 0) return x * x + y * y <= 1.0;
  const double pi = 3.14159265358979323846, rot = a.rotation_deg * pi / 180.0;
  for (int k = 0; k < a.blades; ++k) {
    const double a0 = rot + pi / a.blades + 2.0 * pi * k / a.blades;
    const double a1 = a0 + 2.0 * pi / a.blades;
    const double x0 = std::cos(a0), y0 = std::sin(a0), x1 = std::cos(a1), y1 = std::sin(a1);
    // The centre is on the left of each side, walking the corners counter-clockwise.
    if ((x1 - x0) * (y - y0) - (y1 - y0) * (x - x0) < 0.0) return false;
  }
  return true;
}

// Whether an image pixel offset (x right, y down) from a disc's centre, over its radius, lies
// in the aperture upright, or turned 180 degrees (`turned`). A thin lens images a point behind
// the focus plane upright (its rays cross before the sensor, whose image is viewed turned
// back) and one before it turned.
inline bool inside_disc(const base::Aperture& a, double dx, double dy, bool turned) {
  return turned ? inside_aperture(a, -dx, dy) : inside_aperture(a, dx, -dy);
}

}  // namespace testutil
