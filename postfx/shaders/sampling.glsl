// Clamp-to-edge linear and bilinear sampling at a fractional offset from a texel, written
// once for the reference path (C++ through src/glsl.h) and the GL path. The integer taps are
// clamped to the image; the fraction comes from the offset alone, so it keeps its precision
// far from the origin. Every path, the SIMD one included, samples this way.

// Taps i0, i1 along one axis and the weight t of i1.
struct LinearTaps {
  int i0;
  int i1;
  float t;
};

LinearTaps linearTaps(int centre, float offset, int n) {
  float k = floor(offset);
  int i = centre + int(k);
  return LinearTaps(clamp(i, 0, n - 1), clamp(i + 1, 0, n - 1), offset - k);
}

float lerpTaps(float a, float b, float t) {
  return a + t * (b - a);
}
vec3 lerpTaps(vec3 a, vec3 b, float t) {
  return a + t * (b - a);
}
vec4 lerpTaps(vec4 a, vec4 b, float t) {
  return a + t * (b - a);
}

// The four texels lo, (hi.x, lo.y), (lo.x, hi.y), hi and the fractions along x and y.
struct BilinearTaps {
  ivec2 lo;
  ivec2 hi;
  vec2 f;
};

BilinearTaps bilinearTaps(ivec2 p, vec2 offset, ivec2 size) {
  vec2 k = floor(offset);
  ivec2 i = p + ivec2(k);
  return BilinearTaps(clamp(i, ivec2(0), size - 1), clamp(i + 1, ivec2(0), size - 1), offset - k);
}

// Rows first, then between the rows: the order every path blends in.
vec3 bilinearBlend(vec3 a0, vec3 b0, vec3 a1, vec3 b1, vec2 f) {
  return lerpTaps(lerpTaps(a0, b0, f.x), lerpTaps(a1, b1, f.x), f.y);
}
vec4 bilinearBlend(vec4 a0, vec4 b0, vec4 a1, vec4 b1, vec2 f) {
  return lerpTaps(lerpTaps(a0, b0, f.x), lerpTaps(a1, b1, f.x), f.y);
}
