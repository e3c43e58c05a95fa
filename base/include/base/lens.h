// The thin lens that postfx's CoC, the engine's ground truth and the evaluation share. Focused
// at S1, it images a point at distance S2 to a disc of diameter A f |S2 - S1| / (S2 (S1 - f))
// on the sensor, A = f / N the aperture diameter: the CoC of a point at infinity,
// A f / (S1 - f), times (1 - S1 / S2).
#pragma once

#include <limits>

namespace base {

struct ThinLens {
  float focal_length_mm = 50.0f;
  float f_number = 2.0f;          // +inf: a pinhole (see pinhole())
  float focus_m = 5.0f;           // must be beyond the focal length
  float sensor_width_mm = 36.0f;  // Blender's default (full frame)

  // A pinhole with this framing: the f-number +inf, so the aperture is exactly 0 (every CoC 0,
  // every ground-truth lens sample at the lens centre), not a tiny one faked by a huge N.
  static constexpr ThinLens pinhole(float focal_length_mm, float focus_m,
                                    float sensor_width_mm = 36.0f) {
    return {focal_length_mm, std::numeric_limits<float>::infinity(), focus_m, sensor_width_mm};
  }
  constexpr bool is_pinhole() const { return f_number == std::numeric_limits<float>::infinity(); }

  // The CoC diameter of a point at infinity in pixels of an image this wide (the sensor's
  // width); 0 for a pinhole. In double, as postfx's CoC scale has always been computed.
  double coc_at_infinity_px(int image_width) const {
    const double f = focal_length_mm * 1e-3, aperture = f / f_number, s1 = focus_m;
    const double coc_at_infinity_m = aperture * f / (s1 - f);
    return coc_at_infinity_m / (sensor_width_mm * 1e-3) * image_width;
  }
};

}  // namespace base
