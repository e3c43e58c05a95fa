// GL path, the layered method's splat: each quarter-res pixel adds the highlights that reach it
// (layered_highlights.glsl's weights) to the near or the far layer, a far one where the near
// layer covers the pixel to the near layer as much as it sees past it
// (layered_occlusion.glsl). The CPU walks its tile's list of highlights; here the pixel scans
// the excess image as far as its tile's reach, in the same (row) order, so the same
// highlights add in the same order.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_half;
layout(binding = 1) uniform sampler2D u_share;
layout(binding = 2) uniform sampler2D u_reach;
layout(binding = 3) uniform sampler2D u_excess;
layout(binding = 4) uniform sampler2D u_nearCoc;
layout(binding = 5) uniform sampler2D u_offset;  // each highlight's place within its texel
layout(binding = 0, rgba32f) uniform image2D u_near;
layout(binding = 1, rgba32f) uniform image2D u_far;
uniform int u_lensInversion;
uniform float u_catEye;
layout(std140, binding = 0) uniform CocParams {
#include "coc_params.glsl"
};
#include "common.glsl"
#include "aperture.glsl"
#include "layered_common.glsl"

ivec2 halfSize() {
  return textureSize(u_half, 0);
}
vec4 halfTexel(ivec2 p) {
  return texelFetch(u_half, p, 0);
}
float halfCocAt(ivec2 p) {
  return texelFetch(u_half, p, 0).w;
}
float halfShare(ivec2 p) {
  return texelFetch(u_share, p, 0).r;
}
#include "layered_cateye.glsl"
#include "layered_highlights.glsl"
#include "layered_occlusion.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = halfSize();
  if (any(greaterThanEqual(p, size))) return;
  float reach = 0.5f * texelFetch(u_reach, p / (kLayeredTile / 2), 0).r;  // quarter-res px
  if (reach < 0.25f) return;
  int extent = int(ceil(reach + 1.0f));  // half a texel of ramp, half of offset
  float centre = halfTexel(p).w;
  bool covered = imageLoad(u_near, p).w > 0.0f;
  float nearCoc = texelFetch(u_nearCoc, p, 0).r;
  vec3 nearAdd = vec3(0.0f);
  vec3 farAdd = vec3(0.0f);
  for (int y = max(p.y - extent, 0); y <= min(p.y + extent, size.y - 1); ++y)
    for (int x = max(p.x - extent, 0); x <= min(p.x + extent, size.x - 1); ++x) {
      vec4 e = texelFetch(u_excess, ivec2(x, y), 0);
      if (e.w == 0.0f) continue;
      float coc = halfTexel(ivec2(x, y)).w;
      float w = layeredSplatWeight(p, centre, ivec2(x, y), texelFetch(u_offset, ivec2(x, y), 0).rg,
                                   coc, texelFetch(u_share, ivec2(x, y), 0).r, e.w);
      if (coc <= -kLayeredNearMinCoc) {
        nearAdd += w * vec3(e);
      } else if (covered) {
        if (w == 0.0f) continue;  // out of its disc: no need to trace its ray
        float seen = w * layeredHighlightVisibility(p, ivec2(x, y), coc, nearCoc);
        nearAdd += seen * vec3(e);
      } else {
        farAdd += w * vec3(e);
      }
    }
  if (nearAdd != vec3(0.0f)) imageStore(u_near, p, imageLoad(u_near, p) + vec4(nearAdd, 0.0f));
  if (farAdd != vec3(0.0f)) imageStore(u_far, p, imageLoad(u_far, p) + vec4(farAdd, 0.0f));
}
