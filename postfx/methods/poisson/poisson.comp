// GL path, Poisson gather: postfx/shaders/poisson.glsl per quarter-res pixel. The disc's
// points come from the CPU (postfx::make_poisson_disc) as (x, y, length, unused).
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_half;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
layout(std430, binding = 0) readonly buffer PoissonPoints {
  vec4 points[];
};
uniform int u_poissonCount;
uniform int u_poissonDepthAware;
#include "common.glsl"
#include "sampling.glsl"

ivec2 halfSize() {
  return textureSize(u_half, 0);
}
vec4 halfTexel(ivec2 p) {
  return texelFetch(u_half, p, 0);
}
vec2 poissonPoint(int i) {
  return points[i].xy;
}
float poissonLength(int i) {
  return points[i].z;
}
#include "poisson.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(poissonPixel(p), 1.0f));
}
