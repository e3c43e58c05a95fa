// GL path, one separable Gaussian pass: postfx/shaders/gaussian.glsl per quarter-res pixel,
// along x (u_alongX = 1, reading the quarter-res colour) or y (reading the x pass's output).
// Tap offsets and weights come from the CPU (postfx::gaussian_weights) as (offset, weight).
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_source;
layout(binding = 1) uniform sampler2D u_half;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
layout(std430, binding = 0) readonly buffer GaussTaps {
  vec2 taps[];
};
uniform int u_gaussTaps;
uniform int u_alongX;
#include "common.glsl"
#include "sampling.glsl"

ivec2 gaussSourceSize() {
  return textureSize(u_source, 0);
}
vec3 gaussSource(ivec2 p) {
  return texelFetch(u_source, p, 0).rgb;
}
float gaussCentreCoc(ivec2 p) {
  return texelFetch(u_half, p, 0).a;
}
float gaussTapOffset(int i) {
  return taps[i].x;
}
float gaussTapWeight(int i) {
  return taps[i].y;
}
#include "gaussian.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(gaussianPixel(p, u_alongX), 1.0f));
}
