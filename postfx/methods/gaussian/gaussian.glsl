// One pass of the separable Gaussian, one quarter-res pixel, along x (alongX != 0) or y:
// the taps spread over the pixel's own CoC radius. Expects: gaussSourceSize(),
// gaussSource(ivec2) (rgb), gaussCentreCoc(ivec2), u_gaussTaps, gaussTapOffset(int)
// (normalised, -1..1), gaussTapWeight(int).
vec3 gaussianPixel(ivec2 p, int alongX) {
  float r = cocRadiusQuarterRes(gaussCentreCoc(p));
  ivec2 size = gaussSourceSize();
  vec3 acc = vec3(0.0f);
  for (int i = 0; i < u_gaussTaps; ++i) {
    float o = gaussTapOffset(i) * r;
    vec3 s;
    if (alongX != 0) {
      LinearTaps t = linearTaps(p.x, o, size.x);
      s = lerpTaps(gaussSource(ivec2(t.i0, p.y)), gaussSource(ivec2(t.i1, p.y)), t.t);
    } else {
      LinearTaps t = linearTaps(p.y, o, size.y);
      s = lerpTaps(gaussSource(ivec2(p.x, t.i0)), gaussSource(ivec2(p.x, t.i1)), t.t);
    }
    acc += gaussTapWeight(i) * s;
  }
  return acc;
}
