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
// apothem cos(pi / N). Products and a maximum, no angle of u: the SIMD rows take it a lane at
// a time with the same arithmetic (apertureSideNormal's values hoisted).
vec2 apertureSideNormal(int k) {
  float a = u_apertureRotation + float(k) * (6.28318531f / float(u_apertureBlades));
  return vec2(cos(a), sin(a));
}
float apertureApothem() {
  return cos(3.14159265f / float(u_apertureBlades));
}
float apertureRadiusAt(vec2 u) {
  float x = u.x * u_apertureRatio;
  if (u_apertureBlades < 3) return sqrt(x * x + u.y * u.y);
  vec2 n = apertureSideNormal(0);
  float along = x * n.x + u.y * n.y;
  for (int k = 1; k < u_apertureBlades; ++k) {
    n = apertureSideNormal(k);
    along = max(along, x * n.x + u.y * n.y);
  }
  return along / apertureApothem();
}

// The area of the aperture of radius 1.
float apertureArea() {
  float n = float(u_apertureBlades);
  float area = u_apertureBlades < 3 ? 3.14159265f : 0.5f * n * sin(6.28318531f / n);
  return area / u_apertureRatio;
}

// Cat-eye (optical vignetting): the lens barrel, a second stop in front of the aperture, cuts
// the slanted light that reaches the frame's corners, so a disc there is the aperture cut by a
// circle of the aperture's radius centred at -o (aperture coordinates), o growing with the
// disc's distance from the frame's centre (|o| < 1). The radius at which that circle, scaled
// with the disc, passes through u: the larger root s of |u + s o| = s.
float clipRadiusAt(vec2 u, vec2 o) {
  float uo = u.x * o.x + u.y * o.y;
  float k = 1.0f - (o.x * o.x + o.y * o.y);
  return (uo + sqrt(uo * uo + k * (u.x * u.x + u.y * u.y))) / k;
}

// The area of the aperture of radius 1 cut by the cat-eye's circle at -o: exact for a round
// aperture (two unit circles |o| apart overlap by 2 acos(|o| / 2) - |o| / 2 sqrt(4 - |o|^2)),
// the polygon's area scaled by the same fraction for a bladed one.
float apertureClippedArea(vec2 o) {
  float l = sqrt(o.x * o.x + o.y * o.y);
  float overlap = 2.0f * acos(0.5f * l) - 0.5f * l * sqrt(4.0f - l * l);
  return apertureArea() * overlap / 3.14159265f;
}

// How far (in units of the disc's radius) a disc centred at c reaches pixel p, where d = c - p
// (image px): the aperture point its offset p - c shows, the aperture upright, or turned 180
// degrees when `turned` (a point before the focus plane); cut by the cat-eye's circle at -clip
// (no cut when clip is 0).
float apertureDistance(vec2 d, bool turned, vec2 clip) {
  vec2 u = turned ? vec2(d.x, -d.y) : vec2(-d.x, d.y);
  float r = apertureRadiusAt(u);
  if (clip.x != 0.0f || clip.y != 0.0f) r = max(r, clipRadiusAt(u, clip));
  return r;
}
