// The circular blur's x pass, one quarter-res pixel: per component, the complex 1-D kernel
// over the pixel's own CoC radius, real and imaginary parts per colour channel, handed to
// storeCircularX. Expects: halfSize(), halfTexel(ivec2) (rgb colour, w CoC),
// u_circComponents (1..kMaxCircularComponents), u_circTaps, circTapOffset(int) (-1..1),
// circXWeight(component, tap) (real, imaginary), storeCircularX(ivec2, component, re, im).
void circularXPixel(ivec2 p) {
  vec4 centre = halfTexel(p);
  float r = cocRadiusQuarterRes(centre.w);
  int width = halfSize().x;
  vec3 re[kMaxCircularComponents];
  vec3 im[kMaxCircularComponents];
  for (int c = 0; c < u_circComponents; ++c) {
    re[c] = vec3(0.0f);
    im[c] = vec3(0.0f);
  }
  for (int i = 0; i < u_circTaps; ++i) {
    LinearTaps t = linearTaps(p.x, circTapOffset(i) * r, width);
    vec3 s = lerpTaps(vec3(halfTexel(ivec2(t.i0, p.y))), vec3(halfTexel(ivec2(t.i1, p.y))), t.t);
    for (int c = 0; c < u_circComponents; ++c) {
      vec2 w = circXWeight(c, i);
      re[c] += w.x * s;
      im[c] += w.y * s;
    }
  }
  for (int c = 0; c < u_circComponents; ++c) storeCircularX(p, c, re[c], im[c]);
}
