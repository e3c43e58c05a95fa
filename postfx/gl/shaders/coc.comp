// GL path, CoC pass: postfx/shaders/coc.glsl per full-res pixel.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_depth;
layout(binding = 0, r32f) uniform writeonly image2D u_out;
uniform int u_cocModel;
uniform float u_scalePx;
uniform float u_focusM;
uniform float u_focalRangeM;
uniform float u_maxCocPx;
#include "common.glsl"
#include "coc.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(cocPixel(texelFetch(u_depth, p, 0).r)));
}
