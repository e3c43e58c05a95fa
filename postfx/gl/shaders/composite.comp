// GL path, composite pass: postfx/shaders/composite.glsl per full-res pixel.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_color;
layout(binding = 1) uniform sampler2D u_coc;
layout(binding = 2) uniform sampler2D u_blurred;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
#include "common.glsl"
#include "sampling.glsl"

vec3 sharpColor(ivec2 p) {
  return texelFetch(u_color, p, 0).rgb;
}
float fullCoc(ivec2 p) {
  return texelFetch(u_coc, p, 0).r;
}
ivec2 blurredSize() {
  return textureSize(u_blurred, 0);
}
vec3 blurredTexel(ivec2 p) {
  return texelFetch(u_blurred, p, 0).rgb;
}
#include "composite.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(compositePixel(p), 1.0f));
}
