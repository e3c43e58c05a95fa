// Poisson gather, one quarter-res pixel: the disc's points scaled by the pixel's own CoC
// radius, each bilinearly sampled and weighed by poissonSampleWeight (depth-aware) or 1.
// Expects: halfSize(), halfTexel(ivec2) (rgb colour, w CoC), u_poissonCount,
// u_poissonDepthAware (0 or 1), poissonPoint(int) (unit disc), poissonLength(int).

// Seed eq. 3.10, made robust: a sample weighs its own CoC radius (at least 1), except a
// sample in front of the centre (smaller signed CoC, since the signed CoC grows with depth)
// whose own blur does not reach the centre, `distance` quarter-res pixels away: that one
// weighs 1, so sharp foreground bleeds little onto the blurred background behind it. A
// blurred sample in front (a far highlight before the sky) keeps its full weight.
float poissonSampleWeight(float sampleCocPx, float centreCocPx, float distance) {
  float radius = cocRadiusQuarterRes(sampleCocPx);
  float full = max(radius, 1.0f);
  float reach = clamp(radius - distance + 0.5f, 0.0f, 1.0f);
  return sampleCocPx < centreCocPx ? mix(1.0f, full, reach) : full;
}

vec4 bilinearHalf(ivec2 p, vec2 offset) {
  BilinearTaps t = bilinearTaps(p, offset, halfSize());
  return bilinearBlend(halfTexel(t.lo), halfTexel(ivec2(t.hi.x, t.lo.y)),
                       halfTexel(ivec2(t.lo.x, t.hi.y)), halfTexel(t.hi), t.f);
}

vec3 poissonPixel(ivec2 p) {
  float centre = halfTexel(p).w;
  float r = cocRadiusQuarterRes(centre);
  vec3 sum = vec3(0.0f);
  float weightSum = 0.0f;
  for (int i = 0; i < u_poissonCount; ++i) {
    vec4 s = bilinearHalf(p, poissonPoint(i) * r);
    float w = u_poissonDepthAware != 0 ? poissonSampleWeight(s.w, centre, poissonLength(i) * r)
                                       : 1.0f;
    sum += w * vec3(s);
    weightSum += w;
  }
  return sum / weightSum;
}
