// GL path, the layered method's gather: layered_gather.glsl per quarter-res pixel, the near
// layer, the far layer and the near layer's CoC into three images; the ring points from the
// CPU as an SSBO, the lens (its aperture) as the CoC pass's uniform block.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_half;
layout(binding = 1) uniform sampler2D u_share;
layout(binding = 2) uniform sampler2D u_reach;
layout(binding = 3) uniform sampler2D u_excess;  // the highlights' light, which the splat draws
layout(binding = 0, rgba32f) uniform writeonly image2D u_near;
layout(binding = 1, rgba32f) uniform writeonly image2D u_far;
layout(binding = 2, r32f) uniform writeonly image2D u_nearCoc;
layout(std430, binding = 0) readonly buffer RingPoints {
  vec2 ringPoints[];
};
uniform int u_rings;
uniform int u_ringCount;
uniform int u_lensInversion;
uniform float u_catEye;
layout(std140, binding = 0) uniform CocParams {
#include "coc_params.glsl"
};
#include "common.glsl"
#include "sampling.glsl"
#include "aperture.glsl"
#include "layered_common.glsl"

ivec2 halfSize() {
  return textureSize(u_half, 0);
}
vec4 halfTexel(ivec2 p) {
  return texelFetch(u_half, p, 0) - vec4(texelFetch(u_excess, p, 0).rgb, 0.0f);
}
float halfShare(ivec2 p) {
  return texelFetch(u_share, p, 0).r;
}
float pixelReach(ivec2 p) {
  return texelFetch(u_reach, p / (kLayeredTile / 2), 0).r;
}
vec2 ringPoint(int i) {
  return ringPoints[i];
}
#include "layered_cateye.glsl"
#include "layered_gather.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_near)))) return;
  LayeredLayers l = layeredGatherPixel(p);
  imageStore(u_near, p, l.nearLayer);
  imageStore(u_far, p, l.farLayer);
  imageStore(u_nearCoc, p, vec4(l.nearCoc, 0.0f, 0.0f, 0.0f));
}
