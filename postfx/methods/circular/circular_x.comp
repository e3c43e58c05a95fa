// GL path, the circular blur's x pass: postfx/shaders/circular_x.glsl per quarter-res
// pixel, into an array texture with layer 2c the real and 2c+1 the imaginary part of
// component c. Weights come from the CPU (postfx::make_circular_kernel): offsets[tap] and,
// at c * u_circTaps + tap, (x real, x imaginary, y weight of real, y weight of imaginary).
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_half;
layout(binding = 0, rgba32f) uniform writeonly image2DArray u_out;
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
vec4 halfTexel(ivec2 p) {
  return texelFetch(u_half, p, 0);
}
float circTapOffset(int i) {
  return offsets[i];
}
vec2 circXWeight(int c, int i) {
  return weights[c * u_circTaps + i].xy;
}
void storeCircularX(ivec2 p, int c, vec3 re, vec3 im) {
  imageStore(u_out, ivec3(p, 2 * c), vec4(re, 0.0f));
  imageStore(u_out, ivec3(p, 2 * c + 1), vec4(im, 0.0f));
}
#include "circular_x.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, halfSize()))) return;
  circularXPixel(p);
}
