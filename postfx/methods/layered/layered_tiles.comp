// GL path, the layered method's tiles: layered_tiles.glsl per tile, min and max CoC.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_coc;
layout(binding = 0, rg32f) uniform writeonly image2D u_tiles;
#include "common.glsl"
#include "sampling.glsl"
#include "layered_common.glsl"

ivec2 fullSize() {
  return textureSize(u_coc, 0);
}
float fullCoc(ivec2 p) {
  return texelFetch(u_coc, p, 0).r;
}
#include "layered_tiles.glsl"

void main() {
  ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(t, imageSize(u_tiles)))) return;
  imageStore(u_tiles, t, vec4(layeredTilePixel(t), 0.0f, 0.0f));
}
