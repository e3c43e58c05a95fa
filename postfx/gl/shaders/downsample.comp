// GL path, downsample pass: postfx/shaders/downsample.glsl per quarter-res pixel; the
// quarter-res image holds colour in rgb and the CoC in a.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_color;
layout(binding = 1) uniform sampler2D u_coc;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
#include "common.glsl"
#include "sampling.glsl"

ivec2 fullSize() {
  return textureSize(u_coc, 0);
}
vec4 fullColorCoc(ivec2 p) {
  return vec4(texelFetch(u_color, p, 0).rgb, texelFetch(u_coc, p, 0).r);
}
#include "downsample.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, downsamplePixel(p));
}
