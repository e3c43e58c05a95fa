// GL path, the layered method's downsample: layered_downsample.glsl per quarter-res pixel,
// colour and CoC into one image, the foreground's share of the block into another.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_color;
layout(binding = 1) uniform sampler2D u_coc;
layout(binding = 0, rgba32f) uniform writeonly image2D u_half;
layout(binding = 1, r32f) uniform writeonly image2D u_share;
#include "common.glsl"
#include "sampling.glsl"
#include "layered_common.glsl"

ivec2 fullSize() {
  return textureSize(u_coc, 0);
}
vec4 fullColorCoc(ivec2 p) {
  return vec4(texelFetch(u_color, p, 0).rgb, texelFetch(u_coc, p, 0).r);
}
#include "layered_downsample.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_half)))) return;
  LayeredTexel t = layeredDownsamplePixel(p);
  imageStore(u_half, p, t.colorCoc);
  imageStore(u_share, p, vec4(t.share));
}
