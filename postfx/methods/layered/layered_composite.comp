// GL path, the layered method's composite: layered_composite.glsl per full-res pixel.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_color;
layout(binding = 1) uniform sampler2D u_coc;
layout(binding = 2) uniform sampler2D u_reach;
layout(binding = 3) uniform sampler2D u_near;
layout(binding = 4) uniform sampler2D u_far;
layout(binding = 5) uniform sampler2D u_half;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
#include "common.glsl"
#include "sampling.glsl"
#include "layered_common.glsl"

ivec2 fullSize() {
  return textureSize(u_coc, 0);
}
float fullCoc(ivec2 p) {
  return texelFetch(u_coc, p, 0).r;
}
vec3 sharpColor(ivec2 p) {
  return texelFetch(u_color, p, 0).rgb;
}
float pixelReach(ivec2 p) {
  return texelFetch(u_reach, p / kLayeredTile, 0).r;
}
ivec2 halfSize() {
  return textureSize(u_near, 0);
}
vec4 nearTexel(ivec2 p) {
  return texelFetch(u_near, p, 0);
}
vec3 farTexel(ivec2 p) {
  return texelFetch(u_far, p, 0).rgb;
}
float halfCoc(ivec2 p) {
  return texelFetch(u_half, p, 0).a;
}
#include "layered_composite.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(layeredCompositePixel(p), 1.0f));
}
