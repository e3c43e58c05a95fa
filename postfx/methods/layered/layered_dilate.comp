// GL path, the layered method's dilation: layered_dilate.glsl per tile.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_tiles;
layout(binding = 0, r32f) uniform writeonly image2D u_reach;
uniform int u_tileRadius;
#include "common.glsl"
#include "sampling.glsl"
#include "layered_common.glsl"

ivec2 tileCount() {
  return textureSize(u_tiles, 0);
}
vec2 tileMinMax(ivec2 t) {
  return texelFetch(u_tiles, t, 0).rg;
}
#include "layered_dilate.glsl"

void main() {
  ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(t, imageSize(u_reach)))) return;
  imageStore(u_reach, t, vec4(layeredDilatePixel(t)));
}
