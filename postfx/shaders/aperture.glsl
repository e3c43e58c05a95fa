// The aperture's shape as a disc of blur draws it: a circle or Blender Cycles' regular polygon
// (corners on the circle, at u_apertureRotation +- pi / N: a flat side faces +x at rotation 0),
// squeezed horizontally by u_apertureRatio. Reads coc_params.glsl's aperture members.
//
// A thin lens images an out-of-focus point as the aperture scaled by its CoC: upright for a
// point behind the focus plane (its rays cross before the sensor, and the sensor's image is
// viewed turned back), turned 180 degrees for one before it. Image y points down, aperture y up.

// The radius r at which the aperture scaled by r passes through u (aperture coordinates, x
// right, y up): u lies inside the aperture of radius r when apertureRadiusAt(u) <= r. A
// circle's is |u|; a polygon's is its largest distance along a side's normal over the
// apothem cos(pi / N).
float apertureRadiusAt(vec2 u) {
  float x = u.x * u_apertureRatio;
  float len = sqrt(x * x + u.y * u.y);
  if (u_apertureBlades < 3) return len;
  float sector = 6.28318531f / float(u_apertureBlades);
  float a = atan(u.y, x) - u_apertureRotation;
  float t = a - sector * floor(a / sector + 0.5f);  // the angle from the nearest side's normal
  return len * cos(t) / cos(0.5f * sector);
}

// The area of the aperture of radius 1.
float apertureArea() {
  float n = float(u_apertureBlades);
  float area = u_apertureBlades < 3 ? 3.14159265f : 0.5f * n * sin(6.28318531f / n);
  return area / u_apertureRatio;
}

// How far (in units of the disc's radius) a disc centred at c reaches pixel p, where d = c - p
// (image px): the aperture point its offset p - c shows, the aperture upright, or turned 180
// degrees when `turned` (a point before the focus plane).
float apertureDistance(vec2 d, bool turned) {
  return turned ? apertureRadiusAt(vec2(d.x, -d.y)) : apertureRadiusAt(vec2(-d.x, d.y));
}
