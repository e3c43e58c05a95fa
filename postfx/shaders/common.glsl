// Shared post-FX math, written once. This file is valid GLSL 4.50 and, through
// postfx/src/glsl.h (GLM), valid C++: the scalar reference path and the GL path both
// include it, so a change to the math here reaches both. Keep to the common subset:
// value parameters only, float literals with an f suffix, no GLSL-only built-ins.

// The most components a circular kernel has (the published sets go to 6).
const int kMaxCircularComponents = 6;

// The largest colour value the passes blur: the largest half float, all an engine's HDR
// target can hold. Sums of taps of it stay finite; float max would overflow to +inf.
const float kMaxColor = 65504.0f;

// A colour value the passes can blur: NaN becomes 0 and anything else is held to
// [-kMaxColor, kMaxColor] (+inf to kMaxColor). Selects only: a finite value in range keeps its
// bits, so frames without bad pixels give the same output as before.
float sanitizeColor(float v) {
  return isnan(v) ? 0.0f : clamp(v, -kMaxColor, kMaxColor);
}

vec3 sanitizeColor3(vec3 c) {
  return vec3(sanitizeColor(c.x), sanitizeColor(c.y), sanitizeColor(c.z));
}

// Signed thin-lens circle of confusion, in full-resolution pixels (near < 0 < far).
// scalePx is the CoC of a point at infinity: A f / S1 / sensorWidth * imageWidth.
// c = scalePx * (1 - S1 / S2) is the thin-lens diameter A f |S2 - S1| / (S2 S1), signed, of
// a camera that keeps the pinhole framing while it focuses (base/lens.h derives it).
float cocThinLensPx(float depthM, float scalePx, float focusM, float maxCocPx) {
  return clamp(scalePx * (1.0f - focusM / depthM), -maxCocPx, maxCocPx);
}

// The seed's artist model (its eq. 3.4): blur grows linearly with the distance from the focus
// plane and saturates at focalRange metres, where the CoC reaches maxCocPx.
float cocFocalRangePx(float depthM, float focusM, float focalRangeM, float maxCocPx) {
  float blur = min(abs(depthM - focusM) / focalRangeM, 1.0f);
  return (depthM < focusM ? -blur : blur) * maxCocPx;
}

// How much of a full-res pixel comes from the blurred quarter-res image: none below a
// one-pixel CoC (the sharp frame is right there), all of it from a three-pixel CoC on.
float dofBlendFactor(float cocPx) {
  return clamp((abs(cocPx) - 1.0f) * 0.5f, 0.0f, 1.0f);
}

// The seed's composite (its eq. 3.5), driven by the blend factor of the full-res CoC.
vec3 dofComposite(vec3 sharp, vec3 blurred, float cocPx) {
  return mix(sharp, blurred, dofBlendFactor(cocPx));
}

// Radius of the gather in quarter-res pixels for a full-res CoC diameter.
float cocRadiusQuarterRes(float cocPx) {
  return abs(cocPx) * 0.25f;
}

// One component of Niemitalo's circular kernel at normalised radius x (1 at the disc edge):
// exp(-a x^2) (cos(b x^2) + i sin(b x^2)), as (real, imaginary).
vec2 circularComponent(float x, float a, float b) {
  float x2 = x * x;
  return exp(-a * x2) * vec2(cos(b * x2), sin(b * x2));
}

// Niemitalo's cheaper second pass: with the first pass giving g = gr + i gi and the y weight
// k = kr + i ki, A Re(k g) + B Im(k g) = gr (A kr + B ki) + gi (B kr - A ki). The two real
// weights returned here multiply gr and gi; no imaginary output is needed.
vec2 circularYWeights(vec2 k, float A, float B) {
  return vec2(A * k.x + B * k.y, B * k.x - A * k.y);
}

// Plain 1-D Gaussian at normalised offset t (sigma in the same unit); normalised by the caller.
float gaussianWeight(float t, float sigma) {
  return exp(-0.5f * (t * t) / (sigma * sigma));
}
