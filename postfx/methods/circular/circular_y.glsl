// The circular blur's y pass, one quarter-res pixel: Niemitalo's real weights on the x
// pass's real and imaginary parts, summed over the components, along y over the pixel's own
// CoC radius. Expects: halfSize(), circCentreCoc(ivec2), circXTexel(component, part, ivec2)
// (part 0 real, 1 imaginary; rgb), u_circComponents, u_circTaps, circTapOffset(int),
// circYWeight(component, tap) (weight of the real part, of the imaginary part).
vec3 circularYPixel(ivec2 p) {
  float r = cocRadiusQuarterRes(circCentreCoc(p));
  int height = halfSize().y;
  vec3 acc = vec3(0.0f);
  for (int i = 0; i < u_circTaps; ++i) {
    LinearTaps t = linearTaps(p.y, circTapOffset(i) * r, height);
    ivec2 p0 = ivec2(p.x, t.i0);
    ivec2 p1 = ivec2(p.x, t.i1);
    for (int c = 0; c < u_circComponents; ++c) {
      vec2 w = circYWeight(c, i);
      acc += w.x * lerpTaps(circXTexel(c, 0, p0), circXTexel(c, 0, p1), t.t);
      acc += w.y * lerpTaps(circXTexel(c, 1, p0), circXTexel(c, 1, p1), t.t);
    }
  }
  // The kernel's negative lobes can ring below zero next to bright HDR highlights.
  return max(acc, vec3(0.0f));
}
