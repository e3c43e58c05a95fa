// The thin lens that postfx's CoC, the engine's ground truth and the evaluation share.
//
// The CoC, derived for the camera every one of them is: an image framed by a pinhole of focal
// length f that keeps that framing while it focuses (no focus breathing), as Blender Cycles,
// glTF and game cameras are. The lens, of aperture A = f / N, is focused at S1: a ray leaves
// each point of the aperture towards where the pinhole ray through the pixel meets the plane
// at S1 (Cycles does exactly this). A point at S2 on the axis is then seen through aperture
// point u along a ray that crosses the axis' plane at S2 at offset u (1 - S2 / S1); the
// pinhole projects that offset at S2 to f u (1 / S2 - 1 / S1) on the sensor. Over the aperture
// disc (|u| <= A / 2) that is a disc of diameter
//     c = A f |S2 - S1| / (S2 S1)
// which is A f / S1 (the CoC of a point at infinity) times |1 - S1 / S2|. The textbook
// A f |S2 - S1| / (S2 (S1 - f)) puts the sensor at the image distance f S1 / (S1 - f) instead,
// so its framing breathes with focus, and is S1 / (S1 - f) too large for these cameras: 2.3 %
// at 50 mm focused at 2.2 m, 20 % at 85 mm focused at 0.5 m.
#pragma once

#include <limits>

namespace base {

// The aperture's shape, named and laid out as Blender Cycles names and lays out its camera's:
// a circle (blades 0) or a regular polygon of `blades` corners (3 to 16) on the circle of the
// aperture's radius, turned by rotation_deg counter-clockwise (camera right towards camera up);
// at rotation 0 a flat side faces camera right, its corners at +-180/blades degrees. Then
// squeezed horizontally by `ratio` (Cycles' aperture_ratio: x divided by it; 1 is round).
struct Aperture {
  int blades = 0;
  float rotation_deg = 0.0f;
  float ratio = 1.0f;
  constexpr bool is_round() const { return blades == 0 && ratio == 1.0f; }
};

struct ThinLens {
  float focal_length_mm = 50.0f;
  float f_number = 2.0f;          // +inf: a pinhole (see pinhole())
  float focus_m = 5.0f;           // must be beyond the focal length
  float sensor_width_mm = 36.0f;  // Blender's default (full frame)
  Aperture aperture{};            // its shape; the f-number sets the circle it is inscribed in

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
    const double coc_at_infinity_m = aperture * f / s1;
    return coc_at_infinity_m / (sensor_width_mm * 1e-3) * image_width;
  }
};

}  // namespace base
