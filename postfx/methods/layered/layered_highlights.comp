// GL path, the layered method's highlights: layered_highlights.glsl per quarter-res texel, its
// excess light (rgb) and its disc's total cover (a; 0: no highlight) into one image, which the
// gather subtracts and the splat spreads, and its place within its texel into another (the
// CPU keeps lists instead; the sums are the same).
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_half;
layout(binding = 1) uniform sampler2D u_color;  // full-res
layout(binding = 0, rgba32f) uniform writeonly image2D u_excess;
layout(binding = 1, rg32f) uniform writeonly image2D u_offset;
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
ivec2 fullSize() {
  return textureSize(u_color, 0);
}
vec3 fullColor(ivec2 p) {
  return texelFetch(u_color, p, 0).rgb;
}
#include "layered_cateye.glsl"
#include "layered_highlights.glsl"
#include "layered_highlight_offset.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_excess)))) return;
  vec3 e = layeredHighlightExcess(p);
  vec2 offset = e != vec3(0.0f) ? layeredHighlightOffset(p) : vec2(0.0f);
  float total = e != vec3(0.0f) ? layeredHighlightTotal(p, halfTexel(p).w, offset) : 0.0f;
  imageStore(u_excess, p, vec4(e, total));
  imageStore(u_offset, p, vec4(offset, 0.0f, 0.0f));
}
