// GL path, the circular blur's y pass: postfx/shaders/circular_y.glsl per quarter-res
// pixel, reading the x pass's array texture; tables as in circular_x.comp.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2DArray u_circX;
layout(binding = 1) uniform sampler2D u_half;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
layout(std430, binding = 0) readonly buffer CircularOffsets {
  float offsets[];
};
layout(std430, binding = 1) readonly buffer CircularWeights {
  vec4 weights[];
};
uniform int u_circComponents;
uniform int u_circTaps;
#include "common.glsl"
#include "sampling.glsl"

ivec2 halfSize() {
  return textureSize(u_half, 0);
}
float circCentreCoc(ivec2 p) {
  return texelFetch(u_half, p, 0).a;
}
vec3 circXTexel(int c, int part, ivec2 p) {
  return texelFetch(u_circX, ivec3(p, 2 * c + part), 0).rgb;
}
float circTapOffset(int i) {
  return offsets[i];
}
vec2 circYWeight(int c, int i) {
  return weights[c * u_circTaps + i].zw;
}
#include "circular_y.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(circularYPixel(p), 1.0f));
}
